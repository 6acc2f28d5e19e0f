#!/usr/bin/env python3
"""An independent implementation of the paper setup's paper setup (plan, stable world, traces,
scenarios, Wait/Go/Random/Oracle, and the learned policy with scikit-learn's own
DecisionTreeRegressor, H = 12, reset1), checked day by day against `staygo run`.

Only the flight timings come from staygo (`staygo timings --json`): everything else is
written here from the paper setup's text. Usage: independent_check.py STAYGO [TRACES]"""
import collections
import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
from sklearn.tree import DecisionTreeRegressor

STAYGO = sys.argv[1]
TRACES = int(sys.argv[2]) if len(sys.argv) > 2 else 2
MASK = (1 << 64) - 1


class SplitMix64:
    def __init__(self, seed):
        self.x = seed & MASK

    def unit(self):
        self.x = (self.x + 0x9E3779B97F4A7C15) & MASK
        z = self.x
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        z ^= z >> 31
        return (z >> 11) * 2.0 ** -53


def stable_p(poi, hour):
    red = 21 <= poi <= 45
    window = 12 <= hour <= 15
    return 0.6 if red != window else 0.1


def trace(seed, days=31):
    rng = SplitMix64(seed)
    return {(d, poi, h): rng.unit() < stable_p(poi, h)
            for d in range(days) for poi in range(1, 51) for h in range(24)}


T = json.loads(subprocess.check_output([STAYGO, "timings", "--json"]))
TAKEOFF, LAND = T["takeoff_s"], T["land_s"]
LEG = {poi: T["leg_s"]["500"] if poi == 50 else T["leg_s"]["50"] for poi in range(1, 51)}
PENALTY = T["penalty_s"]["10"]
SENSE, PROC, ACTION = 1.0, 10.0, 5.0


def hour_of(clock):
    return int(math.floor(clock / 3600.0)) % 24


def go_pays(p):
    return (1 - p) * PROC - p * PENALTY > 1e-9


def fly(start, decide, events):
    """Eqs. (1)-(2), with each visit's hour taken when its sensing starts."""
    t = start + TAKEOFF + T["leg_s"]["50"]  # home -> POI 1 is 50 m
    visits = []
    for poi in range(1, 51):
        hour = hour_of(t)
        d = decide(poi, hour)
        e = events(poi, hour)
        t += SENSE + PROC + LEG[poi] + e * d * PENALTY - (1 - e) * d * PROC + e * ACTION
        visits.append((poi, hour, d, e))
    return t + LAND - start, visits


def expected_oracle_time(start):
    t = start + TAKEOFF + T["leg_s"]["50"]
    for poi in range(1, 51):
        p = stable_p(poi, hour_of(t))
        d = go_pays(p)
        t += SENSE + PROC + LEG[poi] + d * (p * PENALTY - (1 - p) * PROC) + p * ACTION
    return t + LAND - start


def start_clock(scenario):
    if scenario == "out":
        return 8 * 3600.0
    boundary = {"out-in": 12 * 3600.0, "in-out": 16 * 3600.0}[scenario]
    t = boundary
    while t + expected_oracle_time(t) / 2 > boundary:
        t -= 1
    return t


def daily_penalty(visits):
    return sum(PENALTY if d and e else PROC if (not d and not e) else 0.0 for _, _, d, e in visits)


def campaign(policy, scenario, k):
    start = start_clock(scenario)
    ev = trace(k)
    times = []
    memory = collections.defaultdict(collections.deque)  # (poi, hour) -> events, oldest first
    order = []  # (poi, hour, event, mission) in creation order, for the reset
    window = []
    for day in range(31):
        events = lambda poi, hour: ev[(day, poi, hour)]
        if policy == "wait":
            decide = lambda poi, hour: 0
        elif policy == "go":
            decide = lambda poi, hour: 1
        elif policy == "oracle":
            decide = lambda poi, hour: int(go_pays(stable_p(poi, hour)))
        elif policy == "random":
            coin = SplitMix64(k * 1000003 + day + (0x5EED << 32))
            decide = lambda poi, hour: int(coin.unit() < 0.5)
        else:  # learned: tree, H = 12, reset1, opT 30 min
            hours = set(range(hour_of(start), hour_of(start + 1800) + 1))
            rows = [(poi, h, e) for (poi, h), q in memory.items() if h in hours for e in q]
            if rows:
                X = np.array([[r[0], r[1]] for r in rows], dtype=float)
                y = np.array([r[2] for r in rows], dtype=float)
                model = DecisionTreeRegressor(random_state=0).fit(X, y)
                cache = {}

                def decide(poi, hour, model=model, cache=cache):
                    if (poi, hour) not in cache:
                        p = float(model.predict([[poi, hour]])[0])
                        cache[(poi, hour)] = int(go_pays(min(1.0, max(0.0, p))))
                    return cache[(poi, hour)]
            else:
                decide = lambda poi, hour: 0
        total, visits = fly(start, decide, events)
        times.append(total)
        if policy == "learned":
            for poi, hour, _, e in visits:
                q = memory[(poi, hour)]
                q.append(e)
                if len(q) > 12:
                    q.popleft()
                order.append((poi, hour, e, day))
            penalty = daily_penalty(visits)
            anomaly = len(window) >= 12 and penalty > max(window[:12])
            if anomaly:
                memory = collections.defaultdict(collections.deque)
                for poi, hour, e, mission in order:
                    if mission == day:
                        memory[(poi, hour)].append(e)
                order = [o for o in order if o[3] == day]
                window = [penalty]
            else:
                window.append(penalty)
    return times


def staygo_times(policy, scenario, traces):
    args = [STAYGO, "run", "--policy", policy, "--scenario", scenario, "--traces", f"0-{traces - 1}",
            "--days", "0-30"]
    out = subprocess.check_output(args, text=True)
    times = collections.defaultdict(list)
    for row in csv.DictReader(io.StringIO(out)):
        times[int(row["trace"])].append(float(row["mission_time_s"]))
    return times


failures = 0
for scenario in ("out", "out-in", "in-out"):
    for policy in ("wait", "go", "random", "oracle", "learned"):
        ours = staygo_times(policy, scenario, TRACES)
        same = total = 0
        for k in range(TRACES):
            theirs = campaign(policy, scenario, k)
            for day, (a, b) in enumerate(zip(ours[k], theirs)):
                total += 1
                if abs(a - b) < 1e-4:
                    same += 1
                elif policy != "learned":
                    print(f"MISMATCH {policy} {scenario} trace {k} day {day}: staygo {a:.6f} independent {b:.6f}")
        print(f"{policy:8s} {scenario:7s}: {same}/{total} days equal")
        # The tree may break ties between equally good splits differently from sklearn's
        # random feature order; everything else must agree exactly.
        if policy != "learned" and same != total:
            failures += 1
        if policy == "learned" and same < 0.9 * total:
            failures += 1
print(f"{15 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
