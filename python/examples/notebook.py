"""A notebook-style tour of the staygo Python package (run it as a script, or cell by cell).

    PYTHONPATH=build/python python3 python/examples/notebook.py
"""
# %% The paper setup, its plan, a world and a trace
import numpy as np

import staygo
from staygo.env import StayGoEnv

setup = staygo.Setup.paper()
print(setup, setup.tasks, setup.scenarios)
plan = staygo.load_plan("paper")
print(plan["name"], plan["pois_m"].shape, "POIs")
world = staygo.load_world("changing")
print(world, "p at POI 7, 09:00, day 25:", world.p(7, 9, 25))
events = staygo.trace("changing", seed=0)  # [day, poi - 1, hour]
print("events on day 0:", int(events[0].sum()), "of", events[0].size, "cells")
timings = staygo.flight_timings()
print("takeoff", timings["takeoff_s"], "s, a 50 m leg", timings["flight_s"][0], "s")

# %% One mission, with its timeline
m = staygo.simulate("learned", day=12, scenario="in-out")
print(f"{m.policy}: {m.mission_time_s:.1f} s, {(m.decisions.decision == 'go').sum()} go")
print(m.timeline.head(8).to_string(index=False))

# %% A campaign as a DataFrame (the rows of `staygo run`)
df = staygo.run("learned", world="changing", traces=(0, 3))
print(df.groupby("day")["ri"].mean().loc[18:24].round(2).to_string())


# %% A policy in ten lines of Python: go where events have been rare at this hour
class Frequency:
    name = "frequency"

    def __init__(self):
        self.seen = {}  # (poi, hour) -> [events, visits]

    def decide(self, visit):
        e, n = self.seen.get((visit.poi, visit.hour), (0, 0))
        p = (e + 1) / (n + 2)  # Laplace's rule
        return "go" if (1 - p) * visit.gain_s > p * visit.penalty_s else "wait"

    def observe(self, outcome):
        e, n = self.seen.get((outcome.poi, outcome.hour), (0, 0))
        self.seen[(outcome.poi, outcome.hour)] = (e + outcome.event, n + 1)


mine = staygo.run(Frequency, world="stable", traces=(0, 4))
learned = staygo.run("learned", world="stable", traces=(0, 4))
print(f"mean RI days 12-30: frequency {mine[mine.day >= 12].ri.mean():.2f} %, "
      f"learned {learned[learned.day >= 12].ri.mean():.2f} %")

# %% The environment: an episode is one mission; the oracle's actions are in info
env = StayGoEnv(world="stable")
obs, info = env.reset()
total, done = 0.0, False
while not done:
    obs, reward, done, truncated, info = env.step(info["oracle_action"])
    total += reward
print(f"oracle episode: return {total:.1f} s, mission {info['mission_time_s']:.1f} s, "
      f"RI {info['ri']:.2f} %")
assert np.isclose(total, -info["mission_time_s"])
