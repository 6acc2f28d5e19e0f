#!/usr/bin/env python3
"""The adaptive policy's safety claims, cell by cell, on a decision benchmark's bench.json.

    staygo bench --policies learned,perceptron,adaptive,oracle-yesterday --no-figures --out B
    scripts/bench_safety.py B/bench.json

Per world and scenario, from `worlds_metrics[world].policies[policy][scenario].ri_percent`
(mean, median, p95, max of the per-mission RI over every trace and day >= 1):

- *no regression*: adaptive's mean, median, p95 and max are each at most learned's and
  perceptron's plus 0.05 pp (the noise allowance);
- with `--bound` and the reference `oracle-yesterday` flown: where the world changes over days
  (`change_day` >= 0), adaptive's worst mission within 1 pp of oracle-yesterday's; everywhere,
  its median at most 1 %.

Prints one line per failed check (world, scenario, metric, adaptive, the other, excess) and a
summary; `--all` prints every cell. Exit status 0 when every check holds, 1 otherwise, 2 on a
file that is not a bench.json with the policies needed. Only the standard library.
"""
import argparse
import json
import sys

POLICY = "adaptive"
BASELINES = ("learned", "perceptron")
REFERENCE = "oracle-yesterday"
METRICS = ("mean", "median", "p95", "max")
NOISE_PP = 0.05


def checks(bench, bound=False):
    """Yields (world, scenario, metric, ours, other_name, other, limit, ok)."""
    metrics = bench["worlds_metrics"]
    for world in bench["worlds"]:
        policies = metrics[world]["policies"]
        for name in (POLICY,) + BASELINES + ((REFERENCE,) if bound else ()):
            if name not in policies:
                raise KeyError(f"world {world}: no '{name}' policy in the benchmark")
        for sc in bench["scenarios"]:
            ours = policies[POLICY][sc]["ri_percent"]
            for base in BASELINES:
                theirs = policies[base][sc]["ri_percent"]
                for m in METRICS:
                    limit = theirs[m] + NOISE_PP
                    yield world, sc, m, ours[m], base, theirs[m], limit, ours[m] <= limit
            if bound:
                ref = policies[REFERENCE][sc]["ri_percent"]
                if metrics[world]["change_day"] >= 0:
                    limit = ref["max"] + 1.0
                    yield (world, sc, "max", ours["max"], REFERENCE + " + 1", ref["max"], limit,
                           ours["max"] <= limit)
                yield world, sc, "median", ours["median"], "1 %", 1.0, 1.0, ours["median"] <= 1.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bench_json")
    parser.add_argument("--bound", action="store_true",
                        help="also check the worst case against oracle-yesterday + 1 pp and "
                        "the median against 1 %%")
    parser.add_argument("--all", action="store_true", help="print every check, not only failures")
    args = parser.parse_args()
    try:
        with open(args.bench_json, encoding="utf-8") as f:
            bench = json.load(f)
        rows = list(checks(bench, args.bound))
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"{args.bench_json}: {e}", file=sys.stderr)
        return 2
    failed = [r for r in rows if not r[-1]]
    for world, sc, m, ours, other, theirs, limit, ok in rows:
        if args.all or not ok:
            verdict = "ok" if ok else "FAIL"
            print(f"{verdict:4} {world:16} {sc:7} {m:6} adaptive {ours:7.2f}  {other:16} "
                  f"{theirs:7.2f}  excess {ours - limit:+.2f} pp")
    print(f"{len(rows) - len(failed)} of {len(rows)} checks hold")
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
