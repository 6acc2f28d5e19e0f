"""DQN on the stay-or-go environment: the follow-up paper's (P25) RL baseline.

    PYTHONPATH=build/python python3 python/examples/dqn.py [--steps N] [--traces K] [--out DIR]

Trains a deep Q-network (PyTorch, CPU; Debian's python3-torch) on staygo.env (several traces
stepped at once), then evaluates the greedy agent as the decision benchmark evaluates a
policy: on the benchmark's worlds and scenarios, traces 0..K-1 (trained on other traces),
61 days, RI per mission against the oracle over days >= 1 (mean, median, worst), next to
`learned`, `perceptron` and `adaptive`: its missions are handed to staygo.bench() as an
external policy ("dqn"), which scores them against its oracle and, with --out, ranks dqn in
the benchmark's report and figures (the same as `staygo bench --external dqn=FILE`).

The agent sees what the environment observes (staygo.env.OBSERVATION): the POI, clock, procT,
penaltyT, and the outcomes remembered at this POI and its neighbours; its memory is the
environment's (the last `history` days per POI and hour), its weights are fixed after training.
"""
import argparse
import json
import os
import sys
import time

import numpy as np

try:
    import torch
    from torch import nn
except ImportError:  # python3-torch is an optional dependency (scripts/install-deps.sh)
    torch = None

import staygo
from staygo.env import OBSERVATION, StayGoEnv, VecStayGoEnv

# Fixed scales so every feature is about 0..1 (the observation is in the units of the setup).
SCALE = np.array([50, 500, 500, 24, 86400, 20, 30, 20, 1, 5, 1, 40, 1, 60], dtype=np.float32)
assert len(SCALE) == len(OBSERVATION)
REWARD_SCALE = 1.0 / 30.0  # seconds -> about one unit per decision


def features(obs):
    return np.asarray(obs, dtype=np.float32) / SCALE


def make_network(hidden=64):
    return nn.Sequential(nn.Linear(len(OBSERVATION), hidden), nn.ReLU(),
                         nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 2))


class Agent:
    """The greedy policy of a Q-network."""

    def __init__(self, net):
        self.net = net

    def act(self, obs):
        with torch.no_grad():
            q = self.net(torch.from_numpy(features(obs)))
        return q.argmax(-1).numpy()


def train(steps, world="stable", scenarios=("out", "out-in", "in-out"), traces=range(100, 108),
          seed=0, log=None, **env_options):
    """DQN with a replay buffer and a target network; n environments stepped in one call."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    envs = [VecStayGoEnv(traces=list(traces), world=world, scenario=s, days=61, **env_options)
            for s in scenarios]
    n = sum(e.num_envs for e in envs)
    net, target = make_network(), make_network()
    target.load_state_dict(net.state_dict())
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    capacity, batch, gamma = 100_000, 128, 0.98
    buf_obs = np.zeros((capacity, len(OBSERVATION)), np.float32)
    buf_next = np.zeros_like(buf_obs)
    buf_act = np.zeros(capacity, np.int64)
    buf_rew = np.zeros(capacity, np.float32)
    buf_done = np.zeros(capacity, np.float32)
    size = head = 0
    obs = [e.reset() for e in envs]
    agent = Agent(net)
    transitions = 0
    while transitions < steps:
        eps = max(0.05, 1.0 - transitions / (0.5 * steps))
        for k, e in enumerate(envs):
            actions = agent.act(obs[k])
            explore = rng.random(e.num_envs) < eps
            actions = np.where(explore, rng.integers(2, size=e.num_envs), actions)
            nxt, rewards, done, info = e.step(actions)
            for i in range(e.num_envs):
                buf_obs[head] = features(obs[k][i])
                # The next state of a finished mission is not this one's: masked by done.
                buf_next[head] = features(nxt[i])
                buf_act[head] = actions[i]
                buf_rew[head] = rewards[i] * REWARD_SCALE
                buf_done[head] = float(done[i])
                head = (head + 1) % capacity
                size = min(size + 1, capacity)
            obs[k] = nxt
        transitions += n
        if size >= 1000:
            for _ in range(max(1, n // 8)):
                idx = rng.integers(size, size=batch)
                o = torch.from_numpy(buf_obs[idx])
                a = torch.from_numpy(buf_act[idx])
                r = torch.from_numpy(buf_rew[idx])
                o2 = torch.from_numpy(buf_next[idx])
                d = torch.from_numpy(buf_done[idx])
                with torch.no_grad():
                    # Double DQN: the online net picks, the target net values.
                    best = net(o2).argmax(1, keepdim=True)
                    y = r + gamma * (1 - d) * target(o2).gather(1, best).squeeze(1)
                q = net(o).gather(1, a.unsqueeze(1)).squeeze(1)
                loss = nn.functional.smooth_l1_loss(q, y)
                opt.zero_grad()
                loss.backward()
                opt.step()
        if transitions // n % 250 == 0:
            target.load_state_dict(net.state_dict())
        if log and transitions // n % 2000 == 0:
            log(f"  {transitions} transitions, epsilon {eps:.2f}")
    return agent


def fly_missions(agent, world="stable", scenario="out", traces=range(0, 2), days=61,
                 **env_options):
    """Every mission of the greedy agent: (world, scenario, trace, day, mission time, RI %)."""
    missions = []
    for k in traces:
        env = StayGoEnv(world=world, scenario=scenario, trace=k, days=days, **env_options)
        for day in range(days):
            obs, info = env.reset()
            done = False
            while not done:
                obs, _, done, _, info = env.step(int(agent.act(obs)))
            missions.append((world, scenario, k, day, info["mission_time_s"], info["ri"]))
    return missions


def evaluate(agent, world="stable", scenario="out", traces=range(0, 2), days=61,
             **env_options):
    """RI (%) of every mission on days >= 1, the benchmark's way."""
    missions = fly_missions(agent, world, scenario, traces, days, **env_options)
    return np.array([m[5] for m in missions if m[3] >= 1])


def metrics(ri):
    return {"mean": float(np.mean(ri)), "median": float(np.median(ri)),
            "worst": float(np.max(ri)), "missions": int(len(ri))}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=100_000, help="training transitions")
    parser.add_argument("--traces", type=int, default=5, help="evaluation traces 0..K-1")
    parser.add_argument("--worlds", default=",".join(staygo.builtin_worlds()))
    parser.add_argument("--json", help="write the results here")
    parser.add_argument("--out", help="write the benchmark (CSV, JSON, figures, report.md with "
                        "dqn ranked) into this folder")
    parser.add_argument("--missions-csv", help="the agent's missions for `staygo bench "
                        "--external dqn=FILE` (default: OUT/dqn_missions.csv)")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    args = parser.parse_args(argv)
    if torch is None:
        print("dqn.py: skipped: PyTorch is not installed (Debian: apt-get install "
              "python3-torch)", file=sys.stderr)
        return 0
    torch.set_num_threads(args.threads)
    worlds = args.worlds.split(",")
    scenarios = ["out", "out-in", "in-out"]
    t0 = time.process_time()
    w0 = time.time()
    agent = train(args.steps, log=print)
    train_cpu, train_wall = time.process_time() - t0, time.time() - w0
    print(f"trained on {args.steps} transitions (stable world, traces 100-107, 3 scenarios): "
          f"{train_cpu / 60:.1f} CPU min, {train_wall / 60:.1f} min wall")
    # The agent's missions go to the benchmark as an external policy: it scores them against
    # its own oracle and ranks "dqn" beside the built-in policies, in bench.json and, with
    # --out, in the benchmark's report and figures.
    missions_csv = args.missions_csv or (f"{args.out}/dqn_missions.csv" if args.out
                                         else "dqn_missions.csv")
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    with open(missions_csv, "w") as f:
        f.write("world,scenario,trace,day,mission_time_s\n")
        for w in worlds:
            for s in scenarios:
                for m in fly_missions(agent, w, s, range(args.traces), 61):
                    f.write(f"{m[0]},{m[1]},{m[2]},{m[3]},{m[4]!r}\n")
    bench = staygo.bench(worlds=worlds, policies=["learned", "perceptron", "adaptive"],
                         traces=args.traces, days=61, external={"dqn": missions_csv},
                         out=args.out or "", figures=bool(args.out))
    results = {"steps": args.steps, "train_cpu_min": train_cpu / 60,
               "train_wall_min": train_wall / 60, "traces": args.traces,
               "missions_csv": missions_csv, "worlds": {}}
    print(f"{'world':<9} {'policy':<11} mean / median / worst RI (%), days 1-60, "
          f"{args.traces} traces x 3 scenarios")
    for w in worlds:
        row = {}
        for p in ("dqn", "learned", "perceptron", "adaptive"):
            m = bench["worlds_metrics"][w]["policies"][p]["all_scenarios"]["ri_percent"]
            row[p] = {"mean": m["mean"], "median": m["median"], "worst": m["max"]}
        results["worlds"][w] = row
        for p, m in row.items():
            print(f"{w:<9} {p:<11} {m['mean']:.2f} / {m['median']:.2f} / {m['worst']:.1f}")
    if args.out:
        print(f"benchmark report with dqn: {args.out}/report.md")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
