#!/usr/bin/env python3
"""staygo beside the operator's ground station (issue 27, item 1), as an operator would run it:
`staygo vehicle --listen A --listen B`, `staygo fly` on link A, and an independent ground
station on link B (node-mavlink, tests/mavlink/node/ground_station.js) that downloads the
vehicle's mission while staygo flies. Checked:
  - B hears staygo's HEARTBEAT: system 1 (the vehicle's), component 191, MAV_TYPE_ONBOARD_CONTROLLER
    (18), MAV_AUTOPILOT_INVALID (8), routed from A as ArduPilot routes it;
  - at least one STATUSTEXT per POI from (1, 191), each at most 50 characters, severity INFO,
    naming the POI; a NAMED_VALUE_FLOAT "staygo_go" per decision whose value is the decision fly
    printed;
  - none of staygo's own traffic (its COMMAND_ACKs, its upload's MISSION_REQUEST_INTs) reaches B;
  - B's download (during the flight) gets the mission staygo uploaded (home, a held waypoint per
    POI, home) and fly is not disturbed: it lands with simulate's decisions and events.
Usage: ground_station_test.py STAYGO SOURCE_DIR"""
import json
import os
import signal
import subprocess
import tempfile
import time

from two_links import Checks, start_vehicle

checks = Checks("ground_station_test")
check, staygo, node_dir = checks.check, checks.staygo, checks.node_dir

tmp = tempfile.mkdtemp(prefix="staygo_gcs_")
plan = os.path.join(tmp, "plan.csv")
with open(plan, "w") as f:
    f.write("x_m,y_m\n0,0\n50,0\n100,0\n100,50\n50,50\n")
world = os.path.join(tmp, "world.toml")
with open(world, "w") as f:
    f.write('name = "small"\ndays = 10\ndefault_probability = 0.5\n[regions]\nall = { pois = "1-4" }\n')
common = ["--plan", plan, "--world", world, "--policy", "go", "--start", "12:30", "--json"]
pois = 4

vehicle, urls = start_vehicle(staygo, ["--speedup", "10", "--duration", "200"])
gcs = None
try:
    check(len(urls) == 2 and all(u.startswith("tcp:127.0.0.1:") for u in urls),
          f"two listening links: {urls}")
    out_json = os.path.join(tmp, "gcs.json")
    host, port = urls[1][4:].rsplit(":", 1)
    gcs = subprocess.Popen(["node", os.path.join(node_dir, "ground_station.js"), host, port,
                            out_json], stdout=subprocess.PIPE, text=True)
    check(gcs.stdout.readline().strip() == "connected", "the ground station connected on B")
    time.sleep(1.5)  # its HEARTBEATs are on B: the vehicle has learned the route
    sim = subprocess.run([staygo, "simulate", "--trace", "3", "--day", "5"] + common,
                         capture_output=True, text=True)
    check(sim.returncode == 0, f"simulate: {sim.stderr}")
    fly = subprocess.run([staygo, "fly", "--connect", urls[0], "--mode", "auto", "--events",
                          "trace:3:5"] + common, capture_output=True, text=True, timeout=300)
    check(fly.returncode == 0, f"fly exit {fly.returncode}: {fly.stderr[-2000:]}")
    time.sleep(1.0)
    gcs.send_signal(signal.SIGTERM)
    gcs.wait(timeout=10)
    with open(out_json) as f:
        seen = json.load(f)
finally:
    if gcs and gcs.poll() is None:
        gcs.kill()
    vehicle.send_signal(signal.SIGTERM)
    vehicle.wait(timeout=10)

if fly.returncode == 0:
    a, b = json.loads(sim.stdout), json.loads(fly.stdout)
    # AUTO against simulate's guided default would differ in time; decisions and events must not.
    check([(d["decision"], d["event"]) for d in a["decisions"]] ==
          [(d["decision"], d["event"]) for d in b["decisions"]],
          "fly's decisions and events equal simulate's")
    check(b["events"][-1]["kind"] == "landed", "fly landed")

ours = [h for h in seen["heartbeats"] if h["compid"] == 191]
check(len(ours) >= 2, f"B heard staygo's HEARTBEAT ({len(ours)})")
check(all(h["sysid"] == 1 and h["type"] == 18 and h["autopilot"] == 8 for h in ours),
      f"staygo's HEARTBEAT: system 1, ONBOARD_CONTROLLER, autopilot INVALID: {ours[:3]}")
check(any(h["compid"] == 1 and h["sysid"] == 1 for h in seen["heartbeats"]),
      "B heard the autopilot's HEARTBEAT")
texts = [t for t in seen["statustexts"] if t["compid"] == 191 and t["sysid"] == 1]
for poi in range(1, pois + 1):
    check(any(t["text"].startswith(f"staygo POI {poi}:") for t in texts),
          f"a STATUSTEXT for POI {poi}: {[t['text'] for t in texts]}")
check(all(len(t["text"]) <= 50 for t in texts), "every STATUSTEXT at most 50 characters")
check(all(t["severity"] == 6 for t in texts), "severity INFO for a mission that completes")
check(any(t["text"].startswith("staygo: mission done") for t in texts), f"the landing's STATUSTEXT: {[t['text'] for t in texts][-3:]}")
go_values = [v["value"] for v in seen["named_values"] if v["compid"] == 191 and v["name"] == "staygo_go"]
if fly.returncode == 0:
    check(go_values == [1.0 if d["decision"] == "go" else 0.0 for d in b["decisions"]],
          f"NAMED_VALUE_FLOAT staygo_go per decision: {go_values}")
check(not seen["foreign"], f"none of staygo's replies reached B: {seen['foreign'][:5]}")
download = seen["download"]
check(download is not None, "B's mission download completed during the flight")
if download:
    items = download["items"]
    check(download["count"] == pois + 2, f"downloaded {download['count']} items, want {pois + 2}")
    check(all(it["command"] == 16 for it in items), "every item a NAV_WAYPOINT")
    check([it["param1"] for it in items[1:pois + 1]] == [3600] * pois,
          f"each POI held (param1 3600): {[it['param1'] for it in items]}")
checks.exit_on_failures()
print(f"ground_station_test: ok ({len(ours)} staygo HEARTBEATs, {len(texts)} STATUSTEXTs, "
      f"a {download['count']}-item download on B during the flight)")
