"""How fast the Python module is next to the C++ it calls, measured in one process.

    PYTHONPATH=build/python python3 python/examples/speed.py

Prints the median time of one StayGoEnv.step from Python and of one C++ EnvCore::step, and of
one mission through Simulator.fly / staygo.simulate from Python (simulate's setup resolved
and its trace drawn at the first call, reused after) and one sim::fly_mission in C++ (the wait
policy, paper setup, stable world), with their ratios. Wall-clock timings on a shared machine:
read the ratio, and run it again when the machine is busy.
"""
import statistics
import time
import timeit

import staygo
from staygo.env import StayGoEnv


def median_step_s(env, steps):
    times = []
    env.reset()
    perf = time.perf_counter
    for _ in range(steps):
        t0 = perf()
        obs, reward, done, truncated, info = env.step(0)
        times.append(perf() - t0)
        if done:
            env.reset()
    return statistics.median(times)


def per_call_s(fn, number, repeat=7):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def main():
    env = StayGoEnv()
    py_step = median_step_s(env, 50_000)
    cpp_step = env._core._time_cpp_steps(50_000, 0)
    sim = staygo.Simulator()
    py_fly = per_call_s(lambda: sim.fly("wait", 0, 0), 2000)
    cpp_fly = min(sim._impl._time_cpp_mission(0, 0, 20_000) for _ in range(7))
    first = time.perf_counter()
    staygo.simulate("wait", trace=1)  # a new setup and trace: resolved and drawn now
    py_simulate_first = time.perf_counter() - first
    py_simulate = per_call_s(lambda: staygo.simulate("wait", trace=1), 2000)
    print(f"env.step            Python {py_step * 1e6:8.2f} us   C++ {cpp_step * 1e6:6.3f} us"
          f"   ratio {py_step / cpp_step:6.1f}  (median)")
    print(f"Simulator.fly       Python {py_fly * 1e6:8.2f} us   C++ {cpp_fly * 1e6:6.3f} us"
          f"   ratio {py_fly / cpp_fly:6.1f}  (one mission, best of 7)")
    print(f"staygo.simulate()   Python {py_simulate * 1e6:8.2f} us   C++ {cpp_fly * 1e6:6.3f} us"
          f"   ratio {py_simulate / cpp_fly:6.1f}  (one mission with its timeline, best of 7; "
          f"the first call, resolving the setup and drawing the trace: "
          f"{py_simulate_first * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
