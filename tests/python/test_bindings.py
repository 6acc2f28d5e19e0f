"""The Python module against the staygo command of the same build: same options, same
numbers to the last printed digit, same messages."""
import json
import math
import os

import numpy as np
import pytest

import staygo
from conftest import SOURCE_DIR, read_csv, read_json

CSV_FORMATS = {  # cmd_run.cpp's fmt formats, in Python's words
    "start_clock_s": "{:.3f}", "mission_time_s": "{:.6f}", "oracle_time_s": "{:.6f}",
    "ri": "{:.6f}", "daily_penalty_s": "{:.6f}",
}


def fmt_g(x):
    """fmt's "{}" of a double: the shortest round-trip text, without a trailing ".0"."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def as_csv_text(df):
    rows = []
    for record in df.to_dict("records"):
        row = {}
        for key, value in record.items():
            if key in CSV_FORMATS:
                row[key] = CSV_FORMATS[key].format(value)
            elif key == "proc_time_s":
                row[key] = fmt_g(value)
            else:
                row[key] = str(value)
        rows.append(row)
    return rows


@pytest.mark.parametrize("args", [
    dict(policy="learned", world="changing", scenario="in-out", traces=(0, 1), days=(0, 40)),
    dict(policy="wait", world="stable", scenario="out", traces=(2, 3)),
    dict(policy="random", world="flip7", scenario="out-in", traces=(0, 0), days=(5, 20)),
    dict(policy="perceptron", world="moving", traces=(1, 1), history=5, learning_rate=0.2),
    dict(policy="adaptive", world="changing", traces=(3, 3), proc_time=8),
    dict(policy="adaptive", world="flip7", traces=(2, 2), days=(0, 30), cell_switch=0.05,
         change_hazard_visit=0.003, declare_threshold=0.95),
    dict(policy="learned", regressor="bayes", memory="inf", reset="reset2", traces=(4, 4),
         proc_time=12.5, start="09:30"),
])
def test_run_equals_cli_csv(cli, tmp_path, args):
    out = tmp_path / "run.csv"
    argv = ["run"]
    for key, value in args.items():
        if isinstance(value, tuple):
            value = f"{value[0]}-{value[1]}"
        argv += ["--" + key.replace("_", "-"), value]
    cli(*argv, "--csv", out)
    expected = read_csv(out)
    got = as_csv_text(staygo.run(**args))
    assert len(got) == len(expected) > 0
    assert got == expected


def test_simulate_equals_cli_json_and_timeline(cli, tmp_path):
    timeline = tmp_path / "timeline.csv"
    text = cli("simulate", "--policy", "learned", "--day", 12, "--scenario", "in-out",
               "--trace", 3, "--json", "--timeline", timeline)
    expected = json.loads(text)
    m = staygo.simulate("learned", day=12, scenario="in-out", trace=3)
    assert m.mission_time_s == expected["mission_time_s"]  # JSON keeps every bit of a double
    assert m.daily_penalty_s == expected["daily_penalty_s"]
    assert m.policy == expected["policy"] and m.world == expected["world"]
    assert list(m.decisions["decision"]) == [d["decision"] for d in expected["decisions"]]
    assert list(m.decisions["event"]) == [d["event"] for d in expected["decisions"]]
    assert list(m.decisions["clock_s"]) == [d["clock_s"] for d in expected["decisions"]]
    rows = read_csv(timeline)
    assert len(rows) == len(m.timeline)
    for row, (_, e) in zip(rows, m.timeline.iterrows()):
        assert row == {"t_s": f"{e.t_s:.3f}", "clock_s": f"{e.clock_s:.3f}", "clock": e.clock,
                       "kind": e.kind, "poi": str(e.poi), "detail": e.detail}


def test_simulate_reuses_a_resolved_setup_but_reads_an_edited_file_again(cli, tmp_path):
    """simulate() keeps resolved setups and traces: a second call equals the first and the CLI,
    and a plan file edited between calls is read again (its size and time are in the key)."""
    plan = tmp_path / "plan.csv"
    with open(os.path.join(SOURCE_DIR, "examples", "plans", "square.csv")) as f:
        square = f.read()
    plan.write_text(square)
    world = os.path.join(SOURCE_DIR, "examples", "worlds", "square.toml")
    first = staygo.simulate("go", plan=str(plan), world=world, trace=2)
    again = staygo.simulate("go", plan=str(plan), world=world, trace=2)
    assert again.mission_time_s == first.mission_time_s
    assert again.timeline.equals(first.timeline)
    expected = json.loads(cli("simulate", "--policy", "go", "--plan", plan, "--world", world,
                              "--trace", 2, "--json"))
    assert first.mission_time_s == expected["mission_time_s"]
    # The same POIs, the last one moved 40 m east: other legs, another mission time.
    lines = square.rstrip("\n").split("\n")
    header = next(line for line in lines if line and not line.startswith("#")).split(",")
    last = lines[-1].split(",")
    x = header.index("x_m")
    last[x] = str(float(last[x]) + 40.0)
    plan.write_text("\n".join(lines[:-1] + [",".join(last)]) + "\n")
    os.utime(plan, ns=(os.stat(plan).st_atime_ns, os.stat(plan).st_mtime_ns + 10**9))
    moved = staygo.simulate("go", plan=str(plan), world=world, trace=2)
    expected = json.loads(cli("simulate", "--policy", "go", "--plan", plan, "--world", world,
                              "--trace", 2, "--json"))
    assert moved.mission_time_s == expected["mission_time_s"]
    assert moved.mission_time_s != first.mission_time_s


def test_python_policy_that_waits_equals_policy_wait():
    wait = staygo.run("wait", world="changing", traces=(0, 2))
    calls = []

    def always_wait(visit):
        calls.append(visit.poi)
        return "wait"

    python = staygo.run(always_wait, world="changing", traces=(0, 2))
    assert len(calls) == 3 * 41 * 50
    columns = [c for c in wait.columns if c != "policy"]
    assert (python[columns] == wait[columns]).all().all()
    assert set(python["policy"]) == {"always_wait"}


def test_python_oracle_equals_policy_oracle():
    """The oracle's rule written in Python from world.p equals --policy oracle, decision by
    decision (a second implementation of the rule, through the whole simulator)."""
    world = staygo.load_world("changing")

    class Oracle:
        name = "python-oracle"

        def decide(self, v):
            p = world.p(v.poi, v.hour, v.day)
            return "go" if (1 - p) * v.gain_s - p * v.penalty_s > 1e-9 else "wait"

    ours = staygo.run(Oracle, world="changing", scenario="out-in", traces=(0, 1))
    theirs = staygo.run("oracle", world="changing", scenario="out-in", traces=(0, 1))
    assert (ours["mission_time_s"] == theirs["mission_time_s"]).all()
    assert (ours["go_count"] == theirs["go_count"]).all()
    # The oracle's own RI is 0 by definition.
    assert (ours["ri"].abs() < 1e-12).all()


def test_policy_object_sees_outcomes_and_missions():
    seen = {"begin": 0, "observe": 0, "end": 0}

    class Counting:
        def begin_mission(self, context):
            seen["begin"] += 1
            assert context["poi_count"] == 50

        def decide(self, visit):
            assert len(visit.results) == visit.poi - 1  # this mission's results so far
            return "go"

        def observe(self, outcome):
            seen["observe"] += 1
            assert outcome.decision == "go"

        def end_mission(self, mission):
            seen["end"] += 1
            assert len(mission["visits"]) == 50

    python = staygo.run(Counting(), traces=(0, 0), days=(0, 4))
    assert seen == {"begin": 5, "observe": 5 * 50, "end": 5}  # days 0..4
    go = staygo.run("go", traces=(0, 0), days=(0, 4))
    assert (python["mission_time_s"] == go["mission_time_s"]).all()


def test_traces_equal_cli(cli, tmp_path):
    out = tmp_path / "trace.csv"
    cli("traces", "--world", "drift", "--seed", 3, "--out", out)
    events = staygo.trace("drift", 3)
    rows = read_csv(out)
    assert events.shape == (61, 50, 24)
    assert len(rows) == events.size
    for r in rows:
        assert events[int(r["day"]), int(r["poi"]) - 1, int(r["hour"])] == (r["event"] == "1")
    assert (staygo.trace_from_csv(str(out)) == events).all()


def test_world_p_and_table():
    w = staygo.load_world("changing")
    table = w.table()
    assert table.shape == (w.day_count, w.poi_count, 24)
    assert w.p(7, 9, 25) == table[25, 6, 9]
    assert w.change_day == 21
    # The changing world swaps 0.1 and 0.6 on day 21 (paper-setup §4).
    assert set(np.unique(table[0])) | set(np.unique(table[21])) <= {0.1, 0.6, 0.0} | set(
        np.unique(table[0]))
    swapped = table[0] != table[21]
    assert swapped.any()
    assert set(zip(table[0][swapped], table[21][swapped])) <= {(0.1, 0.6), (0.6, 0.1)}
    with pytest.raises(IndexError):
        w.p(51, 8, 0)


def test_world_parameters_as_the_cli_sets_them(cli, tmp_path):
    base = staygo.load_world("seasonal")
    assert base.parameters == {"high": 0.6, "low": 0.1}
    w = staygo.load_world("seasonal", parameters={"high": 0.8, "low": 0.2})
    assert w.parameters == {"high": 0.8, "low": 0.2}
    # The seasonal cosine around the new levels: mid +- half the gap (src/world/README.md).
    c = math.cos(2 * math.pi * 10 / 14)
    assert w.p(10, 9, 25) == pytest.approx(0.5 + 0.3 * c, abs=1e-12)
    assert w.p(10, 13, 25) == pytest.approx(0.5 - 0.3 * c, abs=1e-12)
    with pytest.raises(ValueError, match="world parameter 'hgh' is not declared"):
        staygo.load_world("stable", parameters={"hgh": 0.5})
    # run() takes them as the command line's repeatable --world-param.
    out = tmp_path / "run.csv"
    cli("run", "--world", "flip7", "--world-param", "high=0.8", "--world-param", "low=0.2",
        "--traces", "0-0", "--days", "0-9", "--csv", out)
    got = as_csv_text(staygo.run("wait", world="flip7", world_param={"high": 0.8, "low": 0.2},
                                 traces=(0, 0), days=(0, 9)))
    assert got == read_csv(out)
    assert got != as_csv_text(staygo.run("wait", world="flip7", traces=(0, 0), days=(0, 9)))


def test_timings_equal_cli(cli):
    t = json.loads(cli("timings", "--json"))
    ours = staygo.flight_timings()
    assert ours["takeoff_s"] == t["takeoff_s"] and ours["land_s"] == t["land_s"]
    assert ours["model"] == t["model"]
    legs50 = ours["leg_m"] == 50.0
    assert legs50.sum() >= 40
    assert (ours["flight_s"][legs50] == t["leg_s"]["50"]).all()
    assert (ours["penalty_s"][legs50] == t["penalty_s"]["10"]).all()
    assert (ours["gain_s"][legs50] == 10.0).all()  # procT 10 s < the 50 m leg's 15 s


def test_setup_paper_and_from_toml(tmp_path):
    paper = staygo.Setup.paper()
    assert paper.tasks == {"sense_s": 1.0, "proc_s": 10.0, "action_s": 5.0}
    assert paper.scenarios == ["out", "out-in", "in-out"]
    text = open(os.path.join(SOURCE_DIR, "config", "paper.toml")).read()
    changed = tmp_path / "setup.toml"
    changed.write_text(text.replace("proc_time_s = 10", "proc_time_s = 12"))
    mine = staygo.Setup.from_toml(str(changed))
    assert mine.tasks["proc_s"] == 12.0
    a = staygo.simulate("wait", setup=mine)
    b = staygo.simulate("wait", proc_time=12)
    assert a.mission_time_s == b.mission_time_s != staygo.simulate("wait").mission_time_s


def test_errors_carry_the_cli_messages(cli_fails):
    with pytest.raises(ValueError) as e:
        staygo.simulate("wat")
    assert str(e.value) == cli_fails("simulate", "--policy", "wat")
    with pytest.raises(FileNotFoundError) as e:
        staygo.run(world="no-such-world.toml")
    assert str(e.value) == cli_fails("run", "--world", "no-such-world.toml")
    with pytest.raises(FileNotFoundError):
        staygo.simulate(plan="no-such-plan.csv")
    with pytest.raises(ValueError) as e:
        staygo.run(days=(0, 99))
    assert str(e.value) == cli_fails("run", "--days", "0-99")
    with pytest.raises(ValueError) as e:
        staygo.run(memory="0", policy="learned")
    assert str(e.value) == cli_fails("run", "--policy", "learned", "--memory", "0")
    with pytest.raises(ValueError, match="unknown option 'proc_tme'"):
        staygo.simulate(proc_tme=3)
    with pytest.raises(FileNotFoundError):
        staygo.Setup.from_toml("no-such-setup.toml")


def test_keywords_are_checked_by_the_settings_declarations(cli_fails, tmp_path):
    """proc_time= is [mission] proc_time_s's declaration: Python, the CLI's --proc-time and a
    setup TOML refuse the same bad value with the same words; only where it came from (the
    option, or file:line and the setting) is said differently."""
    declared = {(s["section"], s["name"]): s for s in staygo.settings()}
    proc = declared[("mission", "proc_time_s")]
    assert proc["keyword"] == "proc_time" and proc["unit"] == "s"
    assert proc["default"] == "10"  # paper-setup §5's procT, as staygo simulate --help says
    paper = open(os.path.join(SOURCE_DIR, "config", "paper.toml")).read()
    assert "proc_time_s = 10.0" in paper
    for bad_python, bad_text in [(-1, "-1"), (86400.5, "86400.5"), (float("nan"), "nan"),
                                 (1e308, "1e308")]:
        with pytest.raises(ValueError) as e:
            staygo.simulate("wait", proc_time=bad_python)
        from_python = str(e.value)
        assert from_python == cli_fails("simulate", "--policy", "wait", "--proc-time", bad_text)
        assert from_python.startswith("--proc-time: ")
        words = from_python.removeprefix("--proc-time: ")
        assert proc["range"] in words  # the declared range, "[0, 86400] s"
        if bad_text == "nan":
            continue  # TOML's nan is a float, the CLI's and Python's a word: quoted there
        toml = tmp_path / "setup.toml"
        toml.write_text(paper.replace("proc_time_s = 10.0", f"proc_time_s = {bad_text}"))
        line = paper[:paper.index("proc_time_s = 10.0")].count("\n") + 1
        with pytest.raises(ValueError) as t:
            staygo.Setup.from_toml(str(toml))
        assert str(t.value) == f"{toml}:{line}: mission.proc_time_s: {words}"
    # An empty value, as the CLI refuses it (not "'': cannot open the plan file").
    with pytest.raises(ValueError) as e:
        staygo.simulate("wait", plan="")
    assert str(e.value) == cli_fails("simulate", "--policy", "wait", "--plan", "")
    # A learner's setting through Advisor.open: the same declaration as --memory.
    with pytest.raises(ValueError) as e:
        staygo.Advisor.open(tmp_path / "new.db", memory=0)
    assert str(e.value) == cli_fails("run", "--policy", "learned", "--memory", "0")
    assert not (tmp_path / "new.db").exists()


def test_settings_read_back_under_their_declared_names(tmp_path):
    paper = staygo.Setup.paper()
    assert paper.learner == {"regressor": "tree", "memory": 12, "reset": "reset1",
                             "op_time_s": 1800.0, "seed": 0}
    options = paper.options()
    assert options["proc_time"] == 10.0 and options["plan"] == "paper"
    assert options["profile"] == "guided" and "calibration" not in options
    adaptive_names = [s["name"] for s in staygo.settings() if s["section"] == "adaptive"]
    assert "cell_switch" in adaptive_names
    with staygo.Advisor.open(tmp_path / "h.db", memory="inf", regressor="bayes") as a:
        learned = {k: v for k, v in a.settings.items() if k not in adaptive_names}
        assert learned == {"policy": "learned", "regressor": "bayes", "memory": "inf",
                           "reset": "reset1", "op_time_s": 1800.0, "seed": 0}
        assert sorted(a.settings) == sorted(list(learned) + adaptive_names)
    # The adaptive policy's settings are the store's too (schema 5), as the learner's are.
    with staygo.Advisor.open(tmp_path / "a.db", policy="adaptive", cell_switch=0.05,
                             change_hazard_visit=0.003) as a:
        assert a.settings["policy"] == "adaptive"
        assert a.settings["cell_switch"] == 0.05 and a.settings["change_hazard_visit"] == 0.003
        assert a.settings["neighbour_switch"] == 0.05  # the declared default
    with staygo.Advisor.open(tmp_path / "a.db", policy="adaptive") as a:  # the store's values
        assert a.settings["cell_switch"] == 0.05
    with pytest.raises(ValueError, match="--cell-switch 0.01"):
        staygo.Advisor.open(tmp_path / "a.db", policy="adaptive", cell_switch=0.01)
    with pytest.raises(ValueError, match="--cell-switch: 0.5 is outside"):
        staygo.simulate("adaptive", cell_switch=0.5)


def test_errors_from_python_policies():
    with pytest.raises(ValueError, match="'wait' or 'go'"):
        staygo.simulate(lambda v: "stay")
    with pytest.raises(ZeroDivisionError):
        staygo.run(lambda v: 1 / 0, traces=(0, 0))
    with pytest.raises(TypeError):
        staygo.simulate(42)


def test_advisor_reads_the_cli_store(cli, tmp_path):
    db = tmp_path / "exp.db"
    cli("run", "--policy", "learned", "--traces", "5-5", "--days", "0-12", "--db", db,
        "--csv", tmp_path / "run.csv")
    expected = json.loads(cli("advise", "--db", db, "--plan", "paper", "--start", "08:00",
                              "--json"))
    with staygo.Advisor.open(db) as advisor:
        assert advisor.mission_count == 13
        est = advisor.begin_mission("08:00")
        assert est["day"] == expected["day"] == 13
        got = est["estimates"]
        want = expected["estimates"]
        assert len(got) == len(want)
        for (_, g), w in zip(got.iterrows(), want):
            assert (g.poi, g.hour, g.decision) == (w["poi"], w["hour"], w["decision"])
            assert g.p == w["p"] or (math.isnan(g.p) and w["p"] is None)


def test_advisor_flies_a_mission_into_a_store(cli, tmp_path):
    """A mission flown through the Python Advisor (events from trace 0, day 0) is stored as
    the CLI stores one: `staygo history --check` finds it whole."""
    db = tmp_path / "new.db"
    events = staygo.trace("stable", 0)
    timings = staygo.flight_timings()
    advisor = staygo.Advisor.open(db)
    advisor.begin_mission("08:00")
    clock = 8 * 3600 + timings["takeoff_s"] + timings["first_leg_s"]
    for poi in range(1, 51):
        advice = advisor.decide(poi, clock)
        assert advice["decision"] == "wait"  # no experience yet
        event = bool(events[0, poi - 1, int(clock // 3600)])
        advisor.record_visit(poi, clock, advice["decision"], event)
        clock += 1 + 10 + (5 if event else 0) + timings["flight_s"][poi - 1]
    summary = advisor.end_mission(clock + timings["land_s"])
    assert summary["visits"] == 50 and summary["day"] == 0
    with pytest.raises(ValueError):
        advisor.decide(1, clock)  # no mission begun
    advisor.close()
    assert "1 mission" in cli("history", "--db", db) or cli("history", "--db", db).count("\n") >= 1
    cli("history", "--check", "--db", db)
    with pytest.raises(ValueError):
        staygo.Advisor.open(db, regressor="linear")  # the store was made with tree


def test_reproduce_summary_equals_cli(cli, tmp_path):
    out = tmp_path / "results"
    cli("reproduce", "--only", "E1", "--traces", 2, "--jobs", 1, "--out", out, "--quiet",
        "--no-figures")
    expected = read_json(out / "summary.json")
    got = staygo.reproduce(only="E1", traces=2, jobs=2)
    for key in ("wall_time_s",):
        expected.pop(key, None)
        got.pop(key, None)
    got.pop("missions_flown")
    assert got == expected


def test_a_policy_flown_in_the_environment_joins_the_benchmark(tmp_path):
    # Always staying, flown mission by mission in the RL environment and handed to the
    # benchmark as an external policy, must score exactly as the benchmark's own `wait`: the
    # environment and the benchmark agree on traces, start clocks, mission times and the oracle.
    from staygo.env import StayGoEnv
    worlds, days, traces = ["stable", "flip7"], 8, 2
    missions = tmp_path / "stay.csv"
    with open(missions, "w") as f:
        f.write("world,scenario,trace,day,mission_time_s\n")
        for world in worlds:
            for scenario in ("out", "out-in", "in-out"):
                for k in range(traces):
                    env = StayGoEnv(world=world, scenario=scenario, trace=k, days=days)
                    for day in range(days):
                        env.reset()
                        done = False
                        while not done:
                            _, _, done, _, info = env.step(0)
                        f.write(f"{world},{scenario},{k},{day},{info['mission_time_s']!r}\n")
    got = staygo.bench(worlds=worlds, policies=["wait", "go"], traces=traces, days=days,
                       external={"stay_env": str(missions)}, out=str(tmp_path / "b"),
                       figures=False)
    assert got["external_policies"] == {"stay_env": str(missions)}
    for world in worlds:
        by_policy = got["worlds_metrics"][world]["policies"]
        assert by_policy["stay_env"] == by_policy["wait"]
        assert by_policy["stay_env"] != by_policy["go"]
    with pytest.raises(ValueError, match="no mission for world stable, scenario out, trace 2"):
        staygo.bench(worlds=worlds, policies=["wait"], traces=3, days=days,
                     external={"stay_env": str(missions)})
    with pytest.raises(FileNotFoundError):
        staygo.bench(worlds=worlds, policies=["wait"], traces=1, days=days,
                     external={"x": str(tmp_path / "absent.csv")})


def test_bench_equals_cli(cli, tmp_path):
    out = tmp_path / "bench"
    cli("bench", "--worlds", "stable,flip7", "--policies", "wait,learned", "--traces", 2,
        "--days", 8, "--out", out, "--quiet", "--no-figures", "--jobs", 1)
    expected = read_json(out / "bench.json")
    got = staygo.bench(worlds=["stable", "flip7"], policies="wait,learned", traces=2, days=8)
    for d in (expected, got):
        d.pop("wall_time_s", None)
        d.pop("jobs", None)
    assert got == expected


def _main_thread_ticks_during(call):
    """Loop iterations the calling (main) thread makes while another thread runs `call`: a C++
    call that keeps the GIL lets it run only in the few switch intervals around the call."""
    import threading
    started, done = threading.Event(), threading.Event()
    calling = [False]

    def work():
        started.set()
        calling[0] = True
        call()
        calling[0] = False
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        if calling[0]:
            ticks += 1
    worker.join()
    return ticks


def test_long_calls_release_the_gil():
    # reproduce() and bench() return small dicts, so their time is the C++ work; run() and
    # simulate() build DataFrames in Python after the call, which would blur the count.
    import random
    import sys
    old = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)  # a held GIL then yields only ~0.1 ms windows
    try:
        # The control: a C call that holds the GIL (sorting a million ints, ~0.5 s here).
        numbers = list(range(1_000_000))
        random.Random(1).shuffle(numbers)
        held = max(_main_thread_ticks_during(lambda: sorted(numbers)) for _ in range(2))
        calls = {
            "reproduce": lambda: staygo.reproduce(traces=3, jobs=1, figures=False),
            "bench": lambda: staygo.bench(worlds=["stable", "flip7"],
                                          policies=["learned", "perceptron"], traces=20,
                                          days=61, jobs=1),
        }
        for name, call in calls.items():
            ticks = _main_thread_ticks_during(call)
            # Measured on an idle 2-core machine: held 2 000-80 000, reproduce 2-3 million.
            assert ticks > 5 * max(held, 10_000), f"{name}: {ticks} ticks, held control {held}"
    finally:
        sys.setswitchinterval(old)


def test_simulator_and_simulate_fly_the_same_trace_whatever_was_drawn_before(cli):
    """Simulator.fly and simulate keep their drawn traces through one TraceCache (simulate's
    dropped past 64 traces of a setup): a mission is the staygo command's whichever traces were
    drawn before it, in any order, again after the cache was emptied."""
    options = dict(world="changing", scenario="in-out")
    sim = staygo.Simulator(**options)
    for policy in ["go", "wait"]:
        for trace, day in [(3, 20), (0, 5), (3, 20), (70, 1), (0, 5)]:
            time_s, decisions = sim.fly(policy, trace=trace, day=day)
            m = staygo.simulate(policy, trace=trace, day=day, **options)
            assert time_s == m.mission_time_s
            assert [bool(d) for d in decisions] == list(m.decisions["decision"] == "go")
            expected = json.loads(cli("simulate", "--policy", policy, "--world", "changing",
                                      "--scenario", "in-out", "--trace", trace, "--day", day,
                                      "--json"))
            assert time_s == expected["mission_time_s"]
    first = [staygo.simulate("go", trace=k, day=2, **options).mission_time_s for k in range(66)]
    again = [staygo.simulate("go", trace=k, day=2, **options).mission_time_s for k in (0, 1, 65)]
    assert again == [first[0], first[1], first[65]]
    assert len(set(first)) > 1  # the traces differ, so a wrong trace would show
