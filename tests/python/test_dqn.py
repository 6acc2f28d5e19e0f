"""The DQN example learns: a short training run (CPU, one thread, fixed seeds) lowers the
greedy agent's RI on the stable world below its RI before training. Without PyTorch the test
reports itself skipped (exit status 77, ctest's SKIP_RETURN_CODE), never passed."""
import json
import os
import sys

import pytest

from conftest import SOURCE_DIR

try:
    import torch
except ImportError:
    torch = None

sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "examples"))


def test_short_training_lowers_ri_on_the_stable_world():
    if torch is None:
        print("skipped: PyTorch is not installed (Debian: apt-get install python3-torch)")
        pytest.exit("PyTorch is not installed", returncode=77)
    import dqn

    torch.set_num_threads(1)
    torch.manual_seed(0)
    before = dqn.Agent(dqn.make_network())
    ri_before = dqn.evaluate(before, "stable", "out", traces=range(0, 2), days=31)
    agent = dqn.train(20_000, world="stable", scenarios=("out",), traces=range(100, 104),
                      seed=0)
    ri_after = dqn.evaluate(agent, "stable", "out", traces=range(0, 2), days=31)
    print(f"RI before {ri_before.mean():.2f} %, after {ri_after.mean():.2f} %")
    assert len(ri_before) == len(ri_after) == 2 * 30
    assert ri_after.mean() < ri_before.mean()


def test_the_agent_is_ranked_in_the_benchmark_report(tmp_path):
    if torch is None:
        pytest.exit("PyTorch is not installed", returncode=77)
    import dqn

    out = tmp_path / "bench"
    assert dqn.main(["--steps", "2000", "--traces", "1", "--worlds", "stable",
                     "--out", str(out), "--json", str(tmp_path / "dqn.json")]) == 0
    report = (out / "report.md").read_text()
    assert "`dqn`: flown outside staygo bench" in report
    bench = json.loads((out / "bench.json").read_text())
    assert "dqn" in bench["worlds_metrics"]["stable"]["ranking"]
    assert (out / "figures" / "bench_stable.svg").exists()
    # Every mission the agent flew is scored, with its own time.
    flown = {tuple(r[:4]): float(r[4]) for r in
             (line.split(",") for line in (out / "dqn_missions.csv").read_text().splitlines()[1:])}
    scored = [r.split(",") for r in (out / "bench.csv").read_text().splitlines() if ",dqn," in r]
    assert len(scored) == len(flown) == 3 * 61
    for r in scored:  # world,scenario,policy,trace,day,start_clock_s,mission_time_s,...
        assert float(r[6]) == pytest.approx(flown[(r[0], r[1], r[3], r[4])], abs=1e-6)
