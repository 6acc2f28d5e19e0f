"""staygo: should a drone stay or go at each point of interest? (DCOSS-IoT 2024)

The C++ core of staygo as a Python package: the same simulator, policies, experience store,
reproduction and benchmark the ``staygo`` command runs, with the same options (keyword
``proc_time=`` is the CLI's ``--proc-time``), defaults, messages and numbers.

>>> import staygo
>>> m = staygo.simulate("learned", day=12)
>>> m.mission_time_s, m.timeline.head()
>>> df = staygo.run("learned", world="changing", traces=(0, 1), days=(0, 40))
>>> staygo.simulate(lambda visit: "go" if visit.hour < 12 else "wait")

Errors raise ValueError (bad input) or FileNotFoundError (a file that cannot be opened) with
the CLI's one-line message. See python/README.md.
"""
from dataclasses import dataclass, field

import pandas as _pd

from . import _staygo
from ._staygo import (  # noqa: F401  (re-exported)
    Advisor as _Advisor,
    Outcome,
    Setup,
    Visit,
    World,
    builtin_worlds,
    load_plan,
    load_world,
    policy_names,
    settings,
    trace_from_csv,
)

__all__ = [
    "Advisor", "Mission", "Outcome", "Setup", "Simulator", "Visit", "World", "bench",
    "builtin_worlds",
    "flight_timings", "load_plan", "load_world", "policy_names", "reproduce", "run",
    "settings", "simulate", "trace", "trace_from_csv",
]


def _options(setup, options):
    merged = dict(setup.options()) if setup is not None else {}
    merged.update(options)
    return merged


def _split_policy(policy, options):
    """A policy name goes to --policy; anything else is a policy written in Python."""
    if isinstance(policy, str):
        options = dict(options, policy=policy)
        return options, None
    return options, policy


@dataclass
class Mission:
    """One simulated mission: its time, decisions and timeline (staygo simulate).

    ``decisions`` and ``timeline`` are DataFrames made on first use (a DataFrame costs more
    than the mission itself, and a loop over missions often reads only the times).
    """
    policy: str
    plan: str
    world: str
    scenario: str
    trace: int
    day: int
    proc_time_s: float
    start_clock_s: float
    end_clock_s: float
    mission_time_s: float
    daily_penalty_s: float
    _record: object = field(repr=False, compare=False)
    _frames: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def decisions(self):
        """The decisions (poi, hour, clock_s, decision, event, gain_s, penalty_s)."""
        if "decisions" not in self._frames:
            self._frames["decisions"] = _pd.DataFrame(self._record.decisions())
        return self._frames["decisions"]

    @property
    def timeline(self):
        """The timeline (t_s, clock_s, clock, kind, poi, detail: the CSV of ``--timeline``)."""
        if "timeline" not in self._frames:
            self._frames["timeline"] = _pd.DataFrame(self._record.timeline())
        return self._frames["timeline"]


def simulate(policy="wait", *, setup=None, **options):
    """One mission, as ``staygo simulate``: a learner flies the days before ``day`` first.

    policy: a registered name (``staygo.policy_names()``), a callable ``visit -> "wait" | "go"``
    or an object with ``decide(visit)`` (and optionally ``begin_mission(context)``,
    ``observe(outcome)``, ``end_mission(mission)``); a class is instantiated.
    setup: a ``Setup`` (its plan, flight profile, calibration and task times).
    options: the CLI's options of ``staygo simulate``, ``-`` spelled ``_``: world, scenario,
    start, plan, params, profile, calibration, proc_time, sense_time, action_time, trace,
    trace_file, day, regressor, memory, reset, op_time, neighbourhood, history, threshold,
    learning_rate.

    Returns a ``Mission`` with ``decisions`` (poi, hour, clock_s, decision, event, gain_s,
    penalty_s) and ``timeline`` (t_s, clock_s, clock, kind, poi, detail: the CSV of
    ``--timeline``) as DataFrames.
    """
    options, custom = _split_policy(policy, _options(setup, options))
    d = _staygo._simulate(options, custom)
    return Mission(_record=d.pop("record"), **d)


def run(policy="wait", *, setup=None, **options):
    """A campaign, as ``staygo run``: one row per trace and day, the CSV's columns.

    traces / days: ``(first, last)`` inclusive, ``"A-B"`` or one int. ``db=`` an experience
    store (learned or adaptive policy, one trace). Other options as ``simulate``. A policy
    written in Python: a class gets one instance per trace; an instance or a function is
    shared by every trace.
    """
    options, custom = _split_policy(policy, _options(setup, options))
    for key in ("traces", "days"):
        if isinstance(options.get(key), int):
            options[key] = (options[key], options[key])
    return _pd.DataFrame(_staygo._run(options, custom))


def flight_timings(*, setup=None, **options):
    """The flight timings of a setup (plan, params, profile, calibration, task times) as the
    simulator uses them: takeoff_s, land_s, first_leg_s, and per POI (leg to the next
    waypoint) leg_m, flight_s, gain_s and penalty_s as numpy arrays."""
    return _staygo._timings(_options(setup, options))


def trace(world="stable", seed=0, plan="paper"):
    """The trace of seed k (``staygo traces --seed k``) as a bool array [day, poi - 1, hour]."""
    if isinstance(world, str):
        world = load_world(world, plan)
    return world.trace(seed)


def _list(value):
    if value is None:
        return []
    if isinstance(value, str):
        return value.split(",")
    return list(value)


def reproduce(*, setup=None, traces=0, jobs=0, only=None, plan="", world="",
              changing_world="", params="", calibration="", out="", figures=True, png=False):
    """The paper's evaluation (``staygo reproduce``); returns summary.json as a dict (plus
    missions_flown). ``out`` writes the CSV, figures (SVG; ``png=True`` adds PNGs) and report
    there, as the CLI does."""
    return _staygo._reproduce(setup, traces, jobs, _list(only), plan, world, changing_world,
                              params, calibration, out, figures, png)


def bench(*, setup=None, worlds=None, policies=None, traces=20, days=61, jobs=0, plan="",
          params="", calibration="", out="", figures=True, png=False, external=None):
    """The decision benchmark (``staygo bench``); returns bench.json as a dict.

    ``external={"dqn": "dqn_missions.csv"}`` ranks policies flown elsewhere (``--external``):
    each CSV gives mission_time_s per world, scenario, trace and day, scored against the
    benchmark's oracle (see python/examples/dqn.py)."""
    return _staygo._bench(setup, _list(worlds), _list(policies), traces, days, jobs, plan,
                          params, calibration, out, figures, png, dict(external or {}))


class Advisor:
    """The onboard advisor on an experience store (the store of ``staygo run --db``/``fly``).

    >>> a = staygo.Advisor.open("exp.db")            # learned: tree, H = 12, reset1
    >>> est = a.begin_mission(start="08:00")          # p-hat for the mission's context
    >>> advice = a.decide(poi, clock_s)               # {'decision': 'go', 'p': ..., ...}
    >>> a.record_visit(poi, clock_s, advice["decision"], event)
    >>> a.end_mission(end_clock_s)                    # one SQLite transaction
    """

    def __init__(self, impl):
        self._impl = impl

    @classmethod
    def open(cls, path, policy="learned", **options):
        """Opens (or creates) a store; options as the CLI's: regressor, memory, reset,
        op_time (a store keeps the settings it was made with and refuses others)."""
        return cls(_Advisor._open(str(path), dict(options, policy=policy)))

    def begin_mission(self, start="08:00", *, day=None, trace=0, setup=None, **options):
        """Fits the estimator for a mission starting at ``start`` ("HH:MM" or seconds since
        midnight) on the setup's plan (options: plan, params, profile, calibration,
        proc_time, ...). Returns day, missions, has_experience, hours and the estimates
        (poi, hour, p, decision) as a DataFrame."""
        d = self._impl._begin_mission(start, day, trace, _options(setup, options))
        d["estimates"] = _pd.DataFrame(d["estimates"])
        return d

    def decide(self, poi, clock_s):
        return self._impl.decide(poi, clock_s)

    def record_visit(self, poi, clock_s, decision, event):
        return self._impl.record_visit(poi, clock_s, decision, bool(event))

    def end_mission(self, end_clock_s):
        return self._impl.end_mission(end_clock_s)

    def abandon_mission(self):
        return self._impl.abandon_mission()

    def close(self):
        self._impl.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    settings = property(lambda self: self._impl.settings)
    path = property(lambda self: self._impl.path)
    mission_count = property(lambda self: self._impl.mission_count)
    warnings = property(lambda self: self._impl.warnings)

    # The docstrings of the C++ methods.
    decide.__doc__ = _Advisor.decide.__doc__
    record_visit.__doc__ = _Advisor.record_visit.__doc__
    end_mission.__doc__ = _Advisor.end_mission.__doc__


class Simulator:
    """A setup, world and scenario resolved once (options as ``simulate``'s), for flying many
    missions fast: ``Simulator(world="changing").fly("wait", trace=0, day=3)`` returns
    ``(mission_time_s, decisions)`` (a uint8 array, 1 = go) without a timeline or DataFrames.
    """

    def __init__(self, *, setup=None, **options):
        self._impl = _staygo.Simulator(_options(setup, options))

    def fly(self, policy="wait", trace=0, day=0):
        return self._impl.fly(policy, trace, day)
