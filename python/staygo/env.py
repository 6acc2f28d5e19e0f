"""staygo.env: the stay-or-go decision as a reinforcement-learning environment.

``StayGoEnv`` has the Gymnasium API (``reset(seed=None, options=None) -> (obs, info)``,
``step(action) -> (obs, reward, terminated, truncated, info)``) without needing Gymnasium; it
is registered as ``StayGo-v0`` when Gymnasium is importable. An episode is the mission of one
campaign day, flown by the simulator's own loop (``sim::MissionStepper``), one decision per
POI: action 0 stays (waits for the result), 1 goes. The reward is minus the time until the next
decision (the last step: until landing), so an episode's return is minus the mission time.
Days advance across resets; after the world's last day the next trace starts from day 0.
"""
import numpy as np

from . import _staygo

OBSERVATION = (
    "poi", "x_m", "y_m", "hour", "clock_s", "proc_s", "penalty_s", "gain_s",
    "rate", "visits", "near_rate", "near_visits", "today_rate", "day",
)
"""The observation's entries: POI index (1-based) and position (m), hour and clock (s since
midnight) when sensing started, procT, penaltyT and the time going saves; the event rate and
the visits remembered at this POI and hour (the last ``history`` days) and pooled over the
neighbours (POIs within ``neighbourhood_m``); the event rate at the neighbours visited earlier
in this mission; the campaign day."""


class Discrete:
    """Gymnasium's Discrete(n) in brief: actions 0..n-1."""

    def __init__(self, n, seed=None):
        self.n = n
        self.shape = ()
        self.dtype = np.int64
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return int(self._rng.integers(self.n))

    def contains(self, x):
        return int(x) == x and 0 <= x < self.n

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def __repr__(self):
        return f"Discrete({self.n})"


class Box:
    """Gymnasium's Box in brief: real vectors of ``shape`` within [low, high]."""

    def __init__(self, low, high, shape, seed=None):
        self.low = np.broadcast_to(np.asarray(low, dtype=np.float64), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=np.float64), shape).copy()
        self.shape = tuple(shape)
        self.dtype = np.float64
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return self._rng.uniform(self.low, self.high)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def __repr__(self):
        return f"Box({self.shape})"


def _bounds(poi_count, day_count):
    big = 1e6
    low = np.array([1, -big, -big, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], dtype=np.float64)
    high = np.array([poi_count, big, big, 23, 2 * 86400, big, big, big, 1, big, 1, big, 1,
                     day_count - 1], dtype=np.float64)
    return low, high


class StayGoEnv:
    """One mission of a campaign day per episode; stay (0) or go (1) at each POI.

    ``StayGoEnv()`` is the paper setup, stable world, scenario ``out``, trace 0, from day 0.
    Options are the CLI's (``world=``, ``scenario=``, ``plan=``, ``proc_time=``, ``start=``,
    ``params=``, ``profile=``, ``calibration=``...), or a ``setup=`` (staygo.Setup).
    ``history``: outcomes remembered per (POI, hour); ``neighbourhood_m``: who is a neighbour;
    ``days``: fly the world for this many days, a shorter world holding its last day (as
    ``staygo bench`` does; 0: the world's own days).

    ``reset(seed=k)`` starts trace k from its first day (seed selects the trace: the events are
    the trace's, ``staygo traces --seed k``); ``options={"trace": k, "day": d}`` jumps there.
    ``info``: the world's true ``p`` and the oracle's action for the observed POI, the day and
    trace; ``step``'s also ``event`` (the result at the POI just left) and, at the end,
    ``mission_time_s``, ``oracle_time_s`` and ``ri`` (%) as ``staygo run`` reports them.
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, *, setup=None, trace=0, day=0, days=0, history=5, neighbourhood_m=75.0,
                 **options):
        merged = dict(setup.options()) if setup is not None else {}
        merged.update(options)
        self._core = _staygo._EnvCore(merged, trace, day, days, history,
                                      float(neighbourhood_m))
        self._first = (trace, day)
        self._started = False
        self.action_space = Discrete(2)
        low, high = _bounds(self._core.poi_count, self._core.day_count)
        self.observation_space = Box(low, high, (len(OBSERVATION),))
        self.spec = None

    @property
    def poi_count(self):
        return self._core.poi_count

    @property
    def day_count(self):
        return self._core.day_count

    def reset(self, seed=None, options=None):
        """Starts the next day's mission (or trace ``seed`` from day 0; or ``options``' trace
        and day). Returns (observation, info)."""
        options = options or {}
        trace = options.get("trace")
        day = options.get("day")
        if seed is not None:
            self.action_space.seed(seed)
            self.observation_space.seed(seed)
            trace = seed if trace is None else trace
            day = 0 if day is None else day
        if not self._started and trace is None and day is None:
            trace, day = self._first
        self._started = True
        return self._core.reset(trace, day)

    def step(self, action):
        """Stay (0) or go (1) at the observed POI: (observation, reward, terminated,
        truncated, info); the reward is minus the seconds until the next decision."""
        return self._core.step(int(action))

    def render(self):
        return None

    def close(self):
        pass


class VecStayGoEnv:
    """n environments stepped in one call (one trace each: ``traces``), reset automatically:
    when one's mission ends, the observation returned is its next day's first.

    ``step(actions) -> (observations [n, 14], rewards [n], terminated [n], info)`` where info
    holds arrays ``p``, ``oracle_action`` (for the returned observations) and
    ``mission_time_s``, ``oracle_time_s`` (NaN where no mission ended)."""

    def __init__(self, traces=(0,), *, setup=None, day=0, days=0, history=5,
                 neighbourhood_m=75.0, **options):
        merged = dict(setup.options()) if setup is not None else {}
        merged.update(options)
        self._core = _staygo._VecCore(merged, list(traces), day, days, history,
                                      float(neighbourhood_m))
        self.num_envs = self._core.size
        self.single_action_space = Discrete(2)
        low, high = _bounds(self._core.poi_count, self._core.day_count)
        self.single_observation_space = Box(low, high, (len(OBSERVATION),))

    def reset(self):
        return self._core.reset()

    def step(self, actions):
        return self._core.step(np.asarray(actions, dtype=np.int32))


try:  # registered with Gymnasium when it is there; never needed
    import gymnasium as _gymnasium

    _gymnasium.register(id="StayGo-v0", entry_point="staygo.env:StayGoEnv")
except ImportError:  # Gymnasium is not in Debian
    pass
except Exception:  # an older or newer Gymnasium with another register(): stay usable
    pass
