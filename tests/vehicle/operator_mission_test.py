#!/usr/bin/env python3
"""The operator's own mission (issue 27, item 2), as an operator would fly it: an independent
ground station (node-mavlink, tests/mavlink/node/operator_mission.js) uploads a survey mission
to `staygo vehicle` on link B, as QGroundControl does: takeoff, DO_CHANGE_SPEED 5 m/s, four POIs
held 5 s with camera items (DO_DIGICAM_CONTROL, DO_SET_CAM_TRIGG_DIST) and an ROI item between
them, the way home. `staygo fly --mode auto` without --plan flies it on link A. Checked:
  - fly flies it without replacing it: afterwards B downloads exactly the uploaded mission;
  - fly names its POIs (items 3, 6, 8, 10) and the items it keeps;
  - the flight is the flight model's for that mission: the legs flown at 5 m/s on a vehicle
    whose WPNAV_SPEED is 10 m/s, so fly's mission time equals `simulate --profile auto` with
    WPNAV_SPEED 500 (a second computation, through no code of fly's own) within 1 %, with
    the same decisions and events, and differs from simulate at the vehicle's 10 m/s;
  - a mission with an item the flight model does not read (NAV_DELAY) is refused before
    anything flies: one line naming the item, exit 2.
Usage: operator_mission_test.py STAYGO SOURCE_DIR"""
import json
import os
import signal
import subprocess
import tempfile

from two_links import Checks, start_vehicle

checks = Checks("operator_mission_test")
check, staygo, node_dir = checks.check, checks.staygo, checks.node_dir


M_PER_E7 = 0.011131884502145034  # ArduPilot's LOCATION_SCALING_FACTOR (home at 0, 0)


def item(command, frame=2, x=0, y=0, z=0.0, p1=0.0, p2=0.0, p3=0.0, p4=0.0):
    return {"command": command, "frame": frame, "x": x, "y": y, "z": z, "param1": p1,
            "param2": p2, "param3": p3, "param4": p4}


def waypoint(east_m, north_m, hold_s):
    return item(16, 6, round(north_m / M_PER_E7), round(east_m / M_PER_E7), 10.0, hold_s)


pois = [(50, 0), (100, 0), (100, 50), (50, 50)]
mission = [item(16, 0), item(22, 6, z=10.0),                # home, takeoff
           item(178, p1=1, p2=5, p3=-1),                    # 2 DO_CHANGE_SPEED 5 m/s
           waypoint(*pois[0], 5),                           # 3 POI 1
           item(203),                                       # 4 DO_DIGICAM_CONTROL
           item(206, p1=10),                                # 5 DO_SET_CAM_TRIGG_DIST 10 m
           waypoint(*pois[1], 5),                           # 6 POI 2
           item(197),                                       # 7 DO_SET_ROI_NONE
           waypoint(*pois[2], 5),                           # 8 POI 3
           item(206, p1=0),                                 # 9 camera off
           waypoint(*pois[3], 5),                           # 10 POI 4
           waypoint(0, 0, 0)]                               # 11 home
tmp = tempfile.mkdtemp(prefix="staygo_opmission_")
mission_json = os.path.join(tmp, "mission.json")
with open(mission_json, "w") as f:
    json.dump(mission, f)
plan = os.path.join(tmp, "plan.csv")
with open(plan, "w") as f:
    f.write("x_m,y_m\n0,0\n" + "".join(f"{x},{y}\n" for x, y in pois))
world = os.path.join(tmp, "world.toml")
with open(world, "w") as f:
    f.write('name = "small"\ndays = 10\ndefault_probability = 0.5\n[regions]\nall = { pois = "1-4" }\n')
slow = os.path.join(tmp, "slow.parm")
with open(slow, "w") as f:
    f.write("WPNAV_SPEED,500\n")
fast = os.path.join(tmp, "fast.parm")
with open(fast, "w") as f:
    f.write("WPNAV_SPEED,1000\n")
common = ["--world", world, "--policy", "go", "--start", "12:30", "--json"]


def run_vehicle_and(mission_items, fly_args):
    """Upload `mission_items` from B, fly on A, download from B: (fly, downloaded or None)."""
    with open(mission_json, "w") as f:
        json.dump(mission_items, f)
    vehicle, urls = start_vehicle(staygo, ["--speedup", "5", "--duration", "250", "--home", "0,0",
                                           "--home-alt", "0"])
    gcs = None
    out_json = os.path.join(tmp, "downloaded.json")
    try:
        host, port = urls[1][4:].rsplit(":", 1)
        gcs = subprocess.Popen(["node", os.path.join(node_dir, "operator_mission.js"), host, port,
                                mission_json, out_json], stdin=subprocess.PIPE,
                               stdout=subprocess.PIPE, text=True)
        first = gcs.stdout.readline().strip()
        check(first == "uploaded", f"the operator's upload on B: {first}")
        fly = subprocess.run([staygo, "fly", "--connect", urls[0], "--mode", "auto"] + fly_args,
                             capture_output=True, text=True, timeout=300)
        gcs.stdin.write("download\n")
        gcs.stdin.flush()
        done = gcs.stdout.readline().strip()
        gcs.wait(timeout=20)
        downloaded = None
        if done == "downloaded":
            with open(out_json) as f:
                downloaded = json.load(f)
        return fly, downloaded
    finally:
        if gcs and gcs.poll() is None:
            gcs.kill()
        vehicle.send_signal(signal.SIGTERM)
        vehicle.wait(timeout=10)


fly, after = run_vehicle_and(mission, ["--events", "trace:3:5"] + common)
check(fly.returncode == 0, f"fly exit {fly.returncode}: {fly.stderr[-2000:]}")
check("POIs are items 3, 6, 8, 10" in fly.stderr, f"fly names the POIs: {fly.stderr[:1500]}")
check("MAV_CMD_DO_DIGICAM_CONTROL" in fly.stderr and "uploading" not in fly.stderr,
      "fly keeps the camera items and uploads nothing")
check(after is not None, "B downloaded the mission after the flight")
if after is not None:
    check(len(after) == len(mission), f"{len(after)} items after the flight, {len(mission)} uploaded")
    for i, (a, b) in enumerate(zip(mission[1:], after[1:]), start=1):
        same = all(a[k] == b[k] for k in ("command", "frame", "x", "y", "z", "param1", "param2",
                                           "param3", "param4"))
        check(same, f"item {i} after the flight: {b}, uploaded {a}")

sim_slow = subprocess.run([staygo, "simulate", "--plan", plan, "--profile", "auto", "--params",
                           slow, "--trace", "3", "--day", "5"] + common,
                          capture_output=True, text=True)
sim_fast = subprocess.run([staygo, "simulate", "--plan", plan, "--profile", "auto", "--params",
                           fast, "--trace", "3", "--day", "5"] + common,
                          capture_output=True, text=True)
check(sim_slow.returncode == 0 and sim_fast.returncode == 0, f"simulate: {sim_slow.stderr}")
flown_s = None
if fly.returncode == 0 and sim_slow.returncode == 0:
    a, b, c = json.loads(sim_slow.stdout), json.loads(fly.stdout), json.loads(sim_fast.stdout)
    check([(d["decision"], d["event"]) for d in a["decisions"]] ==
          [(d["decision"], d["event"]) for d in b["decisions"]],
          "fly's decisions and events equal simulate's")
    flown_s, model_s, fast_s = b["mission_time_s"], a["mission_time_s"], c["mission_time_s"]
    # `staygo vehicle` runs on the wall clock (x5): the machine's load moves each step by a
    # scheduling delay, hence 1 % here; the exact check, in simulated time, is
    # Decisions/OperatorMissionFlown.* (0.1 %).
    check(abs(flown_s - model_s) <= 0.01 * model_s,
          f"flown {flown_s:.3f} s vs simulate at 5 m/s {model_s:.3f} s (1 %)")
    check(abs(flown_s - fast_s) > 5, f"flown {flown_s:.3f} s vs simulate at 10 m/s {fast_s:.3f} s")
    print(f"mission time: flown {flown_s:.3f} s, simulate WPNAV_SPEED 500 {model_s:.3f} s "
          f"({100 * (flown_s - model_s) / model_s:+.3f} %), WPNAV_SPEED 1000 {fast_s:.3f} s")

# A NAV_DELAY the model does not read: refused before takeoff, naming it, the mission kept.
delayed = mission[:4] + [item(93, p1=5)] + mission[5:]
fly2, after2 = run_vehicle_and(delayed, ["--events", "trace:3:5"] + common)
lines = [l for l in fly2.stderr.splitlines() if l.startswith("staygo: ")]
check(fly2.returncode == 2, f"NAV_DELAY: exit {fly2.returncode}: {fly2.stderr[-800:]}")
check(len(lines) == 1 and "item 4 (MAV_CMD_NAV_DELAY)" in lines[0], f"one line naming it: {lines}")
check(after2 is not None and [i["command"] for i in after2] == [i["command"] for i in delayed],
      "the refused mission stays on the vehicle")
checks.exit_on_failures()
print("operator_mission_test: ok")
