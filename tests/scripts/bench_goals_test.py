#!/usr/bin/env python3
"""scripts/bench_goals.py against a second computation of the same goals from bench.csv.

A small benchmark (3 traces, days 0-30; stable, changing, flip7) with the reference
oracle-yesterday is flown; its per-mission rows (bench.csv) give every goal's value again
here, written out independently of bench.json, and each row the script prints must agree (to
the 2 decimals it prints). Then: oracle-yesterday's column is there only when it was flown, the
exit status is 1 while a goal is missed (0 only if none is), and a file that is not a
bench.json exits 2 with one line.

usage: bench_goals_test.py STAYGO_BINARY SCRIPTS_DIR
"""
import csv
import os
import statistics
import subprocess
import sys
import tempfile

STAYGO, SCRIPTS = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
GOALS = os.path.join(SCRIPTS, "bench_goals.py")
FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
        print("FAIL:", what)


def bench(out, policies):
    r = subprocess.run([STAYGO, "bench", "--no-figures", "--quiet", "--traces", "3", "--days", "31",
                        "--worlds", "stable", "changing", "flip7", "--policies", *policies,
                        "--out", out], capture_output=True, text=True)
    check(r.returncode == 0, f"bench: {r.stderr}")


def table(output):
    """The printed rows: (world, scenario, goal) -> cells after the goal."""
    rows = {}
    for line in output.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 5 and cells[0] in ("stable", "changing", "flip7"):
            rows[(cells[0], cells[1], cells[2])] = cells[3:]
    return rows


def first_number(text):
    return float(text.split()[0].replace("pp", ""))


def expected(csv_file, policy):
    """Each goal's value for `policy`, from the per-mission rows: (world, scenario, goal) -> x."""
    ri = {}  # (world, scenario, policy) -> {day: [ri over traces]}
    with open(csv_file, newline="") as f:
        for row in csv.DictReader(f):
            day = int(row["day"])
            if day == 0:
                continue  # day 0 is not scored
            ri.setdefault((row["world"], row["scenario"], row["policy"]), {}).setdefault(
                day, []).append(float(row["ri_percent"]))
    values = {}
    for (world, sc, p), by_day in ri.items():
        if p != policy:
            continue
        mean = {d: sum(v) / len(v) for d, v in by_day.items()}
        if world == "stable":
            values[(world, sc, "mean RI days 12-30 <= 0.3 %")] = statistics.fmean(
                mean[d] for d in range(12, 31))
            values[(world, sc, "every day >= 3 (to 30) < 1 %")] = max(
                v for d, v in mean.items() if d >= 3)
            learned = {d: sum(v) / len(v) for d, v in ri[(world, sc, "learned")].items()}
            values[(world, sc, "no day worse than learned by > 0.5 pp")] = max(
                mean[d] - learned[d] for d in mean)
        elif world == "changing":
            values[(world, sc, "day 21 <= 5 %")] = mean[21]
            values[(world, sc, "every day >= 23 <= 1 %")] = max(
                v for d, v in mean.items() if d >= 23)
        else:
            missions = [x for v in by_day.values() for x in v]
            values[(world, sc, "median per-mission RI <= 1 %")] = statistics.median(missions)
            rivals = {q: max(x for v in ri[(world, sc, q)].values() for x in v)
                      for q in ("learned", "perceptron")}
            best = min(rivals, key=rivals.get)
            goal = f"worst <= half the better worst ({best} {rivals[best]:.2f})"
            values[(world, sc, goal)] = max(missions)
    return values


def main():
    with tempfile.TemporaryDirectory() as tmp:
        with_ref, without = os.path.join(tmp, "with"), os.path.join(tmp, "without")
        bench(with_ref, ["learned", "perceptron", "adaptive", "oracle-yesterday"])
        bench(without, ["learned", "perceptron", "adaptive"])
        r = subprocess.run([GOALS, os.path.join(with_ref, "bench.json")], capture_output=True,
                           text=True)
        rows = table(r.stdout)
        check(len(rows) == 3 * 3 + 3 * 2 + 3 * 2, f"{len(rows)} goal rows: {r.stdout}")
        check("| oracle-yesterday |" in r.stdout, "no oracle-yesterday column")
        csv_file = os.path.join(with_ref, "bench.csv")
        for column, policy in ((0, "adaptive"), (2, "oracle-yesterday")):
            want = expected(csv_file, policy)
            check(set(want) == set(rows), f"goals differ: {sorted(set(want) ^ set(rows))}")
            for key, x in want.items():
                if key in rows:
                    got = first_number(rows[key][column])
                    check(abs(got - x) <= 0.005 + 1e-9, f"{policy} {key}: printed {got}, rows give {x}")
        # The verdicts: 'yes' exactly when the goal holds, the exit status 1 iff one is missed.
        missed = [k for k, cells in rows.items() if cells[1] == "**no**"]
        check(r.returncode == (1 if missed else 0), f"exit {r.returncode} with {len(missed)} missed")
        check(f"{len(rows) - len(missed)} of {len(rows)} goals met." in r.stdout, "count line")
        r = subprocess.run([GOALS, os.path.join(without, "bench.json")], capture_output=True,
                           text=True)
        check("oracle-yesterday" not in r.stdout and len(table(r.stdout)) == len(rows),
              f"without the reference: {r.stdout}")
        bad = os.path.join(tmp, "bad.json")
        with open(bad, "w") as f:
            f.write('{"worlds": ["stable"]}')
        r = subprocess.run([GOALS, bad], capture_output=True, text=True)
        check(r.returncode == 2 and len(r.stderr.splitlines()) == 1 and bad in r.stderr,
              f"not a bench.json: {r.returncode} {r.stderr!r}")
    if FAILURES:
        print(f"{len(FAILURES)} failure(s)")
        return 1
    print("bench_goals.py agrees with bench.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
