#!/usr/bin/python3
"""scikit-learn parity of the learning engine (paper-setup §5).

usage: sklearn_parity.py STAYGO IFOREST_SCORES [--quick]

Runs randomized experience datasets through `staygo estimate --json` and through scikit-learn
(Debian's python3-sklearn 1.2) on the same rows, and asserts:
  - linear, bayes: equal predictions, 1e-9 relative;
  - tree: identical predictions, except where sklearn's own trees differ between random_state
    values (ties between equally good splits, broken by its random feature order); then ours
    must equal one of sklearn's variants. Such ties are counted and printed.
  - Isolation Forest (through the test-only helper): statistical parity, since the random
    streams differ: labels agree on clear inliers and outliers, and seed-averaged scores
    correlate >= 0.99 with sklearn's.
"""
import collections
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import sklearn
from sklearn.ensemble import IsolationForest
from sklearn.linear_model import BayesianRidge, LinearRegression
from sklearn.tree import DecisionTreeRegressor

TREE_STATES = 24
failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


def apply_memory(rows, h):
    """The H most recent entries per (poi, hour), in creation order."""
    if h is None:
        return rows
    seen = collections.Counter()
    kept = []
    for row in reversed(rows):
        key = (row[0], row[1])
        if seen[key] < h:
            kept.append(row)
            seen[key] += 1
    return kept[::-1]


def run_estimate(staygo, rows, regressor, h, pois, hours):
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write("poi,hour,event\n")
        for poi, hour, event in rows:
            f.write(f"{poi},{hour},{event}\n")
        path = f.name
    try:
        cmd = [staygo, "estimate", "--experience", path, "--regressor", regressor, "--json",
               "--memory", "inf" if h is None else str(h),
               "--pois", f"{pois[0]}-{pois[1]}", "--hours", f"{hours[0]}-{hours[1]}"]
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(path)
    got = json.loads(out)
    query = np.array([[g["poi"], g["hour"]] for g in got], dtype=float)
    return query, np.array([g["p"] for g in got])


def datasets(rng):
    """(name, rows, H) triples: memory-shaped data and the edge cases."""
    out = []
    for k in range(40):  # memory-shaped: POIs 1-50, a few hours, 0/1 events, many repeats
        h0 = int(rng.integers(0, 21))
        n_hours = int(rng.integers(1, 4))
        n_pois = int(rng.choice([5, 20, 50]))
        n = int(rng.choice([30, 100, 400, 1500]))
        red = rng.random(n_pois + 1) < 0.5
        rows = []
        for _ in range(n):
            poi = int(rng.integers(1, n_pois + 1))
            hour = h0 + int(rng.integers(0, n_hours))
            p = 0.6 if red[poi] != (hour % 4 == 0) else 0.1
            rows.append((poi, hour, int(rng.random() < p)))
        h = None if k % 3 else int(rng.choice([8, 12, 20]))
        out.append((f"memory-{k}", rows, h))
    for k in range(8):  # duplicated points: few distinct points, many copies
        pts = [(int(rng.integers(1, 50)), int(rng.integers(6, 18))) for _ in range(int(rng.integers(1, 5)))]
        rows = [pts[int(rng.integers(0, len(pts)))] + (int(rng.random() < 0.4),) for _ in range(int(rng.integers(2, 200)))]
        out.append((f"duplicates-{k}", rows, None))
    for value in (0, 1):  # one distinct target value
        rows = [(int(rng.integers(1, 51)), int(rng.integers(8, 10)), value) for _ in range(80)]
        out.append((f"all-{value}", rows, None))
    out.append(("single-sample", [(7, 9, 1)], None))
    out.append(("single-point-both-events", [(7, 9, 1), (7, 9, 0), (7, 9, 0)], None))
    for k in range(4):  # constant features: one hour only, one POI only
        rows = [(int(rng.integers(1, 51)), 10, int(rng.random() < 0.3)) for _ in range(120)]
        out.append((f"one-hour-{k}", rows, None))
        rows = [(17, int(rng.integers(8, 12)), int(rng.random() < 0.5)) for _ in range(120)]
        out.append((f"one-poi-{k}", rows, None))
    # Exactly collinear features (poi = hour - 5) with whole-number means, so the centred
    # columns are equal and the minimum-norm answer is well defined.
    rows = []
    for hour in range(8, 13):
        for rep in range(6):
            rows.append((hour - 5, hour, int((hour + rep) % 3 == 0)))
    out.append(("collinear", rows, None))
    return out


def check_regressors(staygo, quick):
    rng = np.random.default_rng(20240611)
    ties = []
    checked = 0
    for name, raw_rows, h in datasets(rng)[: 20 if quick else None]:
        rows = apply_memory(raw_rows, h)
        X = np.array([[r[0], r[1]] for r in rows], dtype=float)
        y = np.array([r[2] for r in rows], dtype=float)
        pois = (int(X[:, 0].min()), int(X[:, 0].max()))
        hours = (max(0, int(X[:, 1].min()) - 1), min(23, int(X[:, 1].max()) + 1))
        for regressor in ("linear", "bayes", "tree"):
            query, ours = run_estimate(staygo, raw_rows, regressor, h, pois, hours)
            checked += 1
            if regressor == "linear":
                ref = np.clip(LinearRegression().fit(X, y).predict(query), 0, 1)
            elif regressor == "bayes":
                ref = np.clip(BayesianRidge().fit(X, y).predict(query), 0, 1)
            if regressor in ("linear", "bayes"):
                if not np.allclose(ours, ref, rtol=1e-9, atol=1e-12):
                    worst = int(np.argmax(np.abs(ours - ref)))
                    fail(f"{regressor} {name}: at {query[worst]} ours {ours[worst]!r} sklearn {ref[worst]!r}")
                continue
            variants = []
            for state in range(TREE_STATES):
                pred = DecisionTreeRegressor(random_state=state).fit(X, y).predict(query)
                if not any(np.array_equal(pred, v) for v in variants):
                    variants.append(pred)
            match = any(np.allclose(ours, v, rtol=0, atol=1e-12) for v in variants)
            if len(variants) > 1:
                ties.append((name, len(variants), match))
                print(f"tree tie: {name}: sklearn gives {len(variants)} different trees over "
                      f"{TREE_STATES} random_states; ours {'equals one' if match else 'equals NONE'}")
            if not match:
                worst = int(np.argmax(np.abs(ours - variants[0])))
                fail(f"tree {name}: at {query[worst]} ours {ours[worst]!r} sklearn {variants[0][worst]!r}")
    print(f"regressors: {checked} fits compared; tree ties (sklearn itself ambiguous): {len(ties)}")
    return ties


def check_iforest(helper):
    rng = np.random.default_rng(7)
    seeds = range(10)
    for k in range(6):
        train = np.round(rng.normal(100, 15, size=12), 3)
        # The highest value clearly isolated: a value beyond it follows its path, so it is an
        # outlier for sklearn (a value below the range may or may not be, depending on how
        # isolated the lowest training value is).
        train[3] = train.max() + (60.0 if k % 2 else 300.0)
        lo, hi = train.min(), train.max()
        query = np.concatenate([np.linspace(lo - 50, hi + 50, 40), [np.median(train), 2000.0, -2000.0]])
        ours_scores, ours_labels = [], []
        for seed in seeds:
            text = " ".join(map(repr, train)) + "\n" + " ".join(map(repr, query)) + "\n"
            out = subprocess.run([helper, str(seed)], input=text, check=True, capture_output=True,
                                 text=True).stdout.split("\n")
            ours_scores.append([float(v) for v in out[2].split()])
            ours_labels.append([int(v) for v in out[3].split()])
        ref_scores, ref_labels = [], []
        for seed in seeds:
            forest = IsolationForest(contamination=0.01, random_state=seed).fit(train.reshape(-1, 1))
            ref_scores.append(forest.score_samples(query.reshape(-1, 1)))
            ref_labels.append(forest.predict(query.reshape(-1, 1)))
        ours_mean = np.mean(ours_scores, axis=0)
        ref_mean = np.mean(ref_scores, axis=0)
        corr = np.corrcoef(ours_mean, ref_mean)[0, 1]
        print(f"iforest set {k}: seed-averaged score correlation {corr:.4f}, "
              f"max |diff| {np.max(np.abs(ours_mean - ref_mean)):.4f}")
        if not corr >= 0.99:
            fail(f"iforest set {k}: correlation {corr:.4f} < 0.99")
        if np.any(np.array(ours_scores) > 0) or np.any(np.array(ours_scores) < -1):
            fail(f"iforest set {k}: a score outside [-1, 0]")
        ours_labels = np.array(ours_labels)
        ref_labels = np.array(ref_labels)
        # Clear cases: where every sklearn seed agrees, the majority of ours must agree too.
        for j in range(len(query)):
            if np.all(ref_labels[:, j] == ref_labels[0, j]):
                agree = np.mean(ours_labels[:, j] == ref_labels[0, j])
                if agree < 0.7:
                    fail(f"iforest set {k}: value {query[j]} sklearn always {ref_labels[0, j]}, "
                         f"ours agrees {agree:.0%}")
        j = len(query) - 2
        if not (np.all(ours_labels[:, j] == -1) and np.all(ref_labels[:, j] == -1)):
            fail(f"iforest set {k}: far value {query[j]} not always an outlier")
        if not np.all(ours_labels[:, len(query) - 3] == 1):
            fail(f"iforest set {k}: the median is not always an inlier")


def main():
    staygo, helper = sys.argv[1], sys.argv[2]
    quick = "--quick" in sys.argv
    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}")
    if not sklearn.__version__.startswith("1.2"):
        print("warning: the reference is sklearn 1.2; this is", sklearn.__version__)
    check_regressors(staygo, quick)
    check_iforest(helper)
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("sklearn parity: all passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
