#!/usr/bin/env python3
"""Issue 10's goals for the adaptive policy, checked on a decision benchmark's bench.json.

    staygo bench --no-figures --out bench && scripts/bench_goals.py bench/bench.json

Prints one markdown table row per (world, scenario, goal): the goal, the value reached and the
verdict (exit status 0 when every goal is met, 1 otherwise, 2 on a file that is not a bench.json
with the policies needed). The goals (issue 10, section 3; per scenario, RI against the oracle
with the true p, means over traces):

- stable: the mean of the daily mean RI over days 12-30 <= 0.3 %; every day from day 3 on
  (up to the last day flown) below 1 %; no day where adaptive is worse than learned by more
  than 0.5 pp;
- changing: day 21 (the world's change day) <= 5 %; every day from day 23 on <= 1 %;
- flip7, drift, seasonal, moving: the median per-mission RI <= 1 %, and the worst (maximum)
  per-mission RI at most half of the better worst case of learned and perceptron.

When the benchmark also flew the reference `oracle-yesterday` (`staygo bench --policies ...
oracle-yesterday`: the true p of the day before, i.e. perfect learning from past missions and
none during one), each row also gives its value for the same goal: what knowing the past
perfectly, but nothing of today, would reach.

Only the standard library: bench.json's `worlds_metrics[world].policies[policy][scenario]`
holds `mean_ri_percent_by_day` (days 1..D-1, index 0 = day 1) and `ri_percent` (mean, median,
p95, max over every trace and day >= 1).
"""
import json
import sys

POLICY = "adaptive"
REFERENCE = "oracle-yesterday"
WORLD_GOALS = ("flip7", "drift", "seasonal", "moving")


def day_curve(cell):
    """Day -> mean RI over traces (day 0 is not scored)."""
    return {d + 1: v for d, v in enumerate(cell["mean_ri_percent_by_day"])}


def fmt(x):
    return f"{x:.2f}"


def goal_rows(bench, policy=POLICY):
    """Yields (world, scenario, goal, value, met) for `policy`."""
    metrics = bench["worlds_metrics"]
    for world in bench["worlds"]:
        w = metrics[world]
        policies = w["policies"]
        if policy not in policies:
            raise KeyError(f"world {world}: no '{policy}' policy")
        for sc in bench["scenarios"]:
            ours = policies[policy][sc]
            curve = day_curve(ours)
            if world == "stable":
                days = [d for d in range(12, 31) if d in curve]
                mean = sum(curve[d] for d in days) / len(days)
                yield world, sc, "mean RI days 12-30 <= 0.3 %", fmt(mean), mean <= 0.3
                late = {d: v for d, v in curve.items() if d >= 3}
                worst_day = max(late, key=late.get)
                yield (world, sc, f"every day >= 3 (to {max(late)}) < 1 %",
                       f"{fmt(late[worst_day])} (day {worst_day})", late[worst_day] < 1)
                learned = day_curve(policies["learned"][sc])
                gap = {d: curve[d] - learned[d] for d in curve if d in learned}
                gap_day = max(gap, key=gap.get)
                yield (world, sc, "no day worse than learned by > 0.5 pp",
                       f"{gap[gap_day]:+.2f} pp (day {gap_day})", gap[gap_day] <= 0.5)
            elif world == "changing":
                change = w.get("change_day", 21)
                yield (world, sc, f"day {change} <= 5 %", fmt(curve[change]), curve[change] <= 5)
                late = {d: v for d, v in curve.items() if d >= change + 2}
                worst_day = max(late, key=late.get)
                yield (world, sc, f"every day >= {change + 2} <= 1 %",
                       f"{fmt(late[worst_day])} (day {worst_day})", late[worst_day] <= 1)
            elif world in WORLD_GOALS:
                ri = ours["ri_percent"]
                yield world, sc, "median per-mission RI <= 1 %", fmt(ri["median"]), ri["median"] <= 1
                rivals = {p: policies[p][sc]["ri_percent"]["max"] for p in ("learned", "perceptron")}
                best = min(rivals, key=rivals.get)
                bound = rivals[best] / 2
                yield (world, sc, f"worst <= half the better worst ({best} {fmt(rivals[best])})",
                       f"{fmt(ri['max'])} (goal {fmt(bound)})", ri["max"] <= bound)


def main(argv):
    if len(argv) != 2:
        print("usage: bench_goals.py BENCH.json", file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8") as f:
            bench = json.load(f)
        rows = list(goal_rows(bench))
        with_reference = all(REFERENCE in bench["worlds_metrics"][w]["policies"]
                             for w in bench["worlds"])
        reference = list(goal_rows(bench, REFERENCE)) if with_reference else None
    except (OSError, ValueError, KeyError, TypeError) as e:
        print(f"bench_goals.py: {argv[1]}: not a bench.json with learned, perceptron and "
              f"{POLICY} ({type(e).__name__}: {e})", file=sys.stderr)
        return 2
    print(f"Issue 10's goals for `{POLICY}` ({bench['traces']} traces, days {bench['scored_days']}):\n")
    extra = f" {REFERENCE} |" if reference else ""
    print(f"| world | scenario | goal | reached | met |{extra}")
    print("|---|---|---|---|---|" + ("---|" if reference else ""))
    for i, (world, sc, goal, value, met) in enumerate(rows):
        ref = f" {reference[i][3]} |" if reference else ""
        print(f"| {world} | {sc} | {goal} | {value} | {'yes' if met else '**no**'} |{ref}")
    missed = sum(1 for r in rows if not r[4])
    print(f"\n{len(rows) - missed} of {len(rows)} goals met.")
    return 0 if missed == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
