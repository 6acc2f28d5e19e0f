"""The DQN example learns: a short training run (CPU, one thread, fixed seeds) lowers the
greedy agent's RI on the stable world below its RI before training. Without PyTorch the test
reports itself skipped (exit status 77, ctest's SKIP_RETURN_CODE), never passed."""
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
