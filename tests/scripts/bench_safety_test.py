#!/usr/bin/env python3
"""The adaptive policy's no-regression claim on the held-out worlds, cell by cell.

Flies the benchmark on examples/worlds/heldout/ (learned, perceptron, adaptive; 20 traces, days
0-60, as measured in src/policies/README.md), then:

- recomputes every cell's mean, median, p95 and max per-mission RI from bench.csv (days >= 1,
  quantiles linear between order statistics) independently of bench.json and checks they agree;
- checks the claim from those recomputed values, cell by cell: adaptive's four metrics at most
  learned's and perceptron's + 0.05 pp, except the cells README lists as not met (KNOWN below),
  which must still fail (a stale entry fails the test too);
- checks that scripts/bench_safety.py reports exactly those failures (exit status 1 while any).

usage: bench_safety_test.py STAYGO_BINARY SCRIPTS_DIR WORLDS_DIR
"""
import collections
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile

STAYGO, SCRIPTS, WORLDS = (os.path.abspath(a) for a in sys.argv[1:4])
KNOWN = {  # (world, scenario, metric, other): not met, src/policies/README.md
    ("rhythm", "out-in", "max", "learned"),
    ("rhythm", "out-in", "max", "perceptron"),
}
FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print("FAIL:", what)


def quantile(values, q):
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def main():
    worlds = sorted(glob.glob(os.path.join(WORLDS, "*.toml")))
    with tempfile.TemporaryDirectory() as out:
        r = subprocess.run([STAYGO, "bench", "--no-figures", "--quiet", "--worlds", ",".join(worlds),
                            "--policies", "learned,perceptron,adaptive", "--out", out],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"bench: {r.stderr}")
        with open(os.path.join(out, "bench.json"), encoding="utf-8") as f:
            bench = json.load(f)
        ri = collections.defaultdict(list)
        with open(os.path.join(out, "bench.csv"), encoding="utf-8") as f:
            for row in csv.DictReader(f):
                if int(row["day"]) >= 1:
                    ri[(row["world"], row["scenario"], row["policy"])].append(float(row["ri_percent"]))
        stats = {}
        for key, values in ri.items():
            stats[key] = {"mean": sum(values) / len(values), "median": quantile(values, 0.5),
                          "p95": quantile(values, 0.95), "max": max(values)}
            world, sc, pol = key
            reported = bench["worlds_metrics"][world]["policies"][pol][sc]["ri_percent"]
            for m, v in stats[key].items():
                check(abs(reported[m] - v) < 1e-5, f"{key} {m}: bench.json {reported[m]} vs csv {v}")
        failed = set()
        for world in bench["worlds"]:
            for sc in bench["scenarios"]:
                ours = stats[(world, sc, "adaptive")]
                for other in ("learned", "perceptron"):
                    theirs = stats[(world, sc, other)]
                    for m in ("mean", "median", "p95", "max"):
                        if ours[m] > theirs[m] + 0.05:
                            failed.add((world, sc, m, other))
        check(failed == KNOWN, f"cells not met {sorted(failed)}, documented {sorted(KNOWN)}")
        s = subprocess.run([sys.executable, os.path.join(SCRIPTS, "bench_safety.py"),
                            os.path.join(out, "bench.json")], capture_output=True, text=True)
        printed = {tuple(l.split()[1:4]) + (l.split()[6],) for l in s.stdout.splitlines()
                   if l.startswith("FAIL")}
        check(printed == failed, f"bench_safety.py printed {sorted(printed)}, expected {sorted(failed)}")
        check(s.returncode == (1 if failed else 0), f"bench_safety.py exit {s.returncode}")
    print(f"{len(FAILURES)} failures")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
