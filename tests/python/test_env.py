"""The RL environment against the simulator: the return is minus simulate's mission time for
the same decisions, info carries the oracle, days advance across resets."""
import numpy as np
import pytest

import staygo
from staygo.env import OBSERVATION, StayGoEnv, VecStayGoEnv


def play(env, choose):
    obs, info = env.reset()
    total, decisions, terminated = 0.0, [], False
    while not terminated:
        action = choose(obs, info)
        decisions.append(action)
        obs, reward, terminated, truncated, info = env.step(action)
        assert not truncated and reward < 0
        total += reward
    return total, decisions, info


def scripted(decisions):
    """A Python policy replaying decisions (0 stay, 1 go) in visiting order."""
    return lambda visit: "go" if decisions[visit.poi - 1] else "wait"


@pytest.mark.parametrize("options", [
    dict(), dict(world="changing", scenario="in-out", trace=3, day=25),
    dict(world="flip7", scenario="out-in", proc_time=16, trace=1, day=9),
])
def test_return_is_minus_the_mission_time_of_simulate(options):
    env = StayGoEnv(**options)
    rng = np.random.default_rng(7)
    total, decisions, info = play(env, lambda obs, info: int(rng.integers(2)))
    assert len(decisions) == env.poi_count == 50
    sim_options = {k: v for k, v in options.items()}
    m = staygo.simulate(scripted(decisions), **sim_options)
    assert total == pytest.approx(-m.mission_time_s, rel=0, abs=1e-9)
    assert info["mission_time_s"] == m.mission_time_s
    # The oracle's time as `staygo run` has it for that trace and day.
    row = staygo.run("oracle", world=options.get("world", "stable"),
                     scenario=options.get("scenario", "out"),
                     proc_time=options.get("proc_time", 10), traces=options.get("trace", 0),
                     days=options.get("day", 0))
    assert info["oracle_time_s"] == row["mission_time_s"][0]


def test_observation_and_info():
    env = StayGoEnv()
    obs, info = env.reset()
    assert obs.shape == env.observation_space.shape == (len(OBSERVATION),)
    assert env.observation_space.contains(obs)
    assert env.action_space.n == 2 and env.action_space.contains(env.action_space.sample())
    named = dict(zip(OBSERVATION, obs))
    assert named["poi"] == 1 and named["day"] == 0 and named["visits"] == 0
    assert named["proc_s"] == 10 and named["hour"] == 8
    world = staygo.load_world("stable")
    assert info["p"] == world.p(1, 8, 0)
    p, gain, penalty = info["p"], named["gain_s"], named["penalty_s"]
    assert info["oracle_action"] == int((1 - p) * gain - p * penalty > 1e-9)


def test_oracle_actions_fly_the_oracle_mission():
    env = StayGoEnv(world="changing", scenario="out-in")
    for day in range(3):
        total, _, info = play(env, lambda obs, info: info["oracle_action"])
        assert info["day"] == day  # days advance across resets
        assert info["mission_time_s"] == info["oracle_time_s"] and info["ri"] == 0.0


def test_waiting_agent_equals_policy_wait_per_day():
    env = StayGoEnv(world="changing", trace=2)
    rows = staygo.run("wait", world="changing", traces=(2, 2))
    for day in range(41):
        total, _, info = play(env, lambda obs, info: 0)
        assert info["day"] == day
        assert info["mission_time_s"] == rows["mission_time_s"][day]
        assert info["ri"] == pytest.approx(rows["ri"][day], abs=1e-12)
    obs, info = env.reset()  # after the last day: the next trace, day 0
    assert (info["trace"], info["day"]) == (3, 0)


def test_memory_counts_the_days_seen():
    env = StayGoEnv()
    for day in range(7):
        obs, info = env.reset()
        visits = dict(zip(OBSERVATION, obs))["visits"]
        assert visits == min(day, 5)  # history 5: the latest five days at 08:00 at POI 1
        while not env.step(1)[2]:
            pass
    obs, info = env.reset(seed=4)  # a new trace from day 0: an empty memory
    assert (info["trace"], info["day"]) == (4, 0) and dict(zip(OBSERVATION, obs))["visits"] == 0
    obs, info = env.reset(options={"day": 30})
    assert info["day"] == 30


def test_vectorised_equals_single():
    vec = VecStayGoEnv(traces=[0, 1, 2], world="changing")
    singles = [StayGoEnv(world="changing", trace=k) for k in range(3)]
    obs = vec.reset()
    for k, env in enumerate(singles):
        o, _ = env.reset()
        assert (obs[k] == o).all()
    rng = np.random.default_rng(1)
    ended = 0
    for _ in range(120):  # two missions and some
        actions = rng.integers(2, size=3)
        obs, rewards, done, info = vec.step(actions)
        for k, env in enumerate(singles):
            o, r, t, _, i = env.step(int(actions[k]))
            assert r == rewards[k] and t == done[k]
            if t:
                ended += 1
                assert info["mission_time_s"][k] == i["mission_time_s"]
                o, _ = env.reset()
            assert (obs[k] == o).all()
    assert ended == 6


def test_env_errors():
    with pytest.raises(ValueError):
        StayGoEnv(world="stable", day=31)
    with pytest.raises(FileNotFoundError):
        StayGoEnv(world="none.toml")
    env = StayGoEnv()
    env.reset()
    with pytest.raises(ValueError):
        env.step(2)
    with pytest.raises(ValueError):
        StayGoEnv(foo=1)
