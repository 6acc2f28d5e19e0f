#!/usr/bin/env python3
"""Adversarial inputs for every file staygo reads and every option that is a count, an index, a
seed, an id or a duration: several hundred malformed cases, generated here.

Each case must be refused as bad input: exit status 2, no signal, exactly one line on stderr,
that line naming the file (its path) or the option, no C++ library text in it, and no hang (a
generous per-case guard, not a timing assertion). A command that must not write (record's store)
must leave no file behind.

Usage: adversarial_inputs.py STAYGO_BINARY SOURCE_DIR [--list]
"""
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import tempfile

GUARD_S = 120  # per case; a hang, not a slow machine, is what this catches
LIBRARY_TEXT = ("json.exception", "basic_filebuf", "vector::", "std::", "_M_", "what()",
                "terminate called", "bad_alloc", "ExperienceMemory:", "out_of_range",
                "stoi", "stod", "lexical")

BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e308", "-1e308", "1e999", "1e12", "-1e12", "",
               "abc", "0x10", "1.5.2", "--1", "1e", "\u00e9", "12abc", "+-3"]
BAD_COUNTS = ["-1", "4294967296", "2147483648", "18446744073709551616", "99999999999999999999",
              "1.5", "nan", "inf", "", "abc", "1e3", "0x10", "-0x1", " ", "1 2", "--", "+-1"]


class Cases:
    def __init__(self, tmp):
        self.tmp = tmp
        self.items = []
        self.n = 0

    def file(self, name, content, binary=False):
        self.n += 1
        path = os.path.join(self.tmp, f"{self.n:04d}_{name}")
        mode = "wb" if binary else "w"
        with open(path, mode) as f:
            f.write(content)
        return path

    def add(self, label, argv, names, no_file=None):
        self.items.append((label, argv, names, no_file))


def plan_csv_cases(c):
    base = [("x_m", "y_m"), ("0", "0"), ("50", "0"), ("50", "50")]
    for row in (1, 2):
        for col in (0, 1):
            for bad in BAD_NUMBERS:
                rows = [list(r) for r in base]
                rows[row][col] = bad
                p = c.file("plan.csv", "\n".join(",".join(r) for r in rows) + "\n")
                c.add(f"plan.csv row {row} col {col} = {bad!r}", ["simulate", "--policy", "go", "--plan", p], [p])
    others = {
        "empty": "",
        "header only": "x_m,y_m\n",
        "home only": "x_m,y_m\n0,0\n",
        "bad header": "x,y\n0,0\n1,1\n",
        "three fields": "x_m,y_m\n0,0,0\n1,1\n",
        "one field": "x_m,y_m\n0,0\n1\n",
        "far poi": "x_m,y_m\n0,0\n6400000,0\n",
        "far home": "x_m,y_m\n1e9,0\n1e9,10\n",
        "bom bad": "\ufeffx_m;y_m\n0;0\n",
        "binary": "\x00\x01\x02\xff",
        "too many pois": "x_m,y_m\n" + "\n".join(f"{i % 100},{i // 100}" for i in range(10002)) + "\n",
    }
    for label, text in others.items():
        p = c.file("plan.csv", text)
        c.add(f"plan.csv {label}", ["simulate", "--policy", "go", "--plan", p], [p])
    d = os.path.join(c.tmp, "a_directory.csv")
    os.makedirs(d, exist_ok=True)
    c.add("plan is a directory", ["simulate", "--policy", "go", "--plan", d], [d])
    c.add("plan missing", ["simulate", "--policy", "go", "--plan", os.path.join(c.tmp, "nope.csv")], ["nope.csv"])


def wpl_line(i, frame, cmd, lat, lon):
    return f"{i}\t0\t{frame}\t{cmd}\t0\t0\t0\t0\t{lat}\t{lon}\t10\t1"


def plan_wpl_cases(c):
    good = [("39.3617", "22.944"), ("39.3622", "22.944"), ("39.3622", "22.9450")]
    for row in range(3):
        for col in (0, 1):
            for bad in BAD_NUMBERS + ["91", "-90.5", "181", "-180.01"]:
                pts = [list(p) for p in good]
                pts[row][col] = bad
                lines = ["QGC WPL 110"] + [wpl_line(i, 0 if i == 0 else 3, 16, a, b) for i, (a, b) in enumerate(pts)]
                p = c.file("plan.waypoints", "\n".join(lines) + "\n")
                c.add(f"wpl row {row} col {col} = {bad!r}", ["simulate", "--policy", "go", "--plan", p], [p])
    others = {
        "90 deg away": ["QGC WPL 110", wpl_line(0, 0, 16, 0, 0), wpl_line(1, 3, 16, 0, 90)],
        "antipode": ["QGC WPL 110", wpl_line(0, 0, 16, 10, 10), wpl_line(1, 3, 16, -10, -170)],
        "index gap": ["QGC WPL 110", wpl_line(0, 0, 16, 1, 1), wpl_line(2, 3, 16, 1, 1.0001)],
        "index huge": ["QGC WPL 110", wpl_line(0, 0, 16, 1, 1), wpl_line(4294967297, 3, 16, 1, 1.0001)],
        "command wraps to 16": ["QGC WPL 110", wpl_line(0, 0, 16, 1, 1), wpl_line(1, 3, 4294967312, 1, 1.0001)],
        "frame local": ["QGC WPL 110", wpl_line(0, 0, 16, 1, 1), wpl_line(1, 1, 16, 1, 1.0001)],
        "no pois": ["QGC WPL 110", wpl_line(0, 0, 16, 1, 1)],
        "only header": ["QGC WPL 110"],
        "wrong version": ["QGC WPL 120", wpl_line(0, 0, 16, 1, 1)],
        "11 fields": ["QGC WPL 110", "0\t0\t0\t16\t0\t0\t0\t0\t1\t1\t10"],
        "13 fields": ["QGC WPL 110", "0\t0\t0\t16\t0\t0\t0\t0\t1\t1\t10\t1\t1"],
    }
    for label, lines in others.items():
        p = c.file("plan.waypoints", "\n".join(lines) + "\n")
        c.add(f"wpl {label}", ["simulate", "--policy", "go", "--plan", p], [p])


def qgc_plan(items, home=(39.3617, 22.944, 0), file_type="Plan"):
    return {"fileType": file_type, "version": 1, "mission": {"plannedHomePosition": list(home), "items": items}}


def wp(lat, lon, command=16):
    return {"type": "SimpleItem", "command": command, "params": [0, 0, 0, 0, lat, lon, 10]}


def plan_json_cases(c):
    for bad in ["nan", "1e999", "-1e999", '"39"', "null", "true", "[]", "{}", "91", "-91", "181", "1e308"]:
        for where in ("lat", "lon", "home_lat", "home_lon"):
            doc = qgc_plan([wp(39.3622, 22.944)])
            text = json.dumps(doc)
            marker = {"lat": "39.3622", "lon": "22.944, 10", "home_lat": "[39.3617", "home_lon": "22.944, 0]"}[where]
            repl = {"lat": bad, "lon": f"{bad}, 10", "home_lat": f"[{bad}", "home_lon": f"{bad}, 0]"}[where]
            assert marker in text, (marker, text)
            p = c.file("m.plan", text.replace(marker, repl, 1))
            c.add(f".plan {where} = {bad}", ["simulate", "--policy", "go", "--plan", p], [p])
    for depth in (65, 200, 5000, 100000):
        text = '{"fileType":"Plan","mission":{"plannedHomePosition":[1,1,0],"items":' + "[" * depth + "]" * depth + "}}"
        p = c.file("deep.plan", text)
        c.add(f".plan nested {depth}", ["simulate", "--policy", "go", "--plan", p], [p])
        nested = wp(1, 1.0001)
        for _ in range(depth):
            nested = {"type": "ComplexItem", "Items": [nested]}
        try:
            text = json.dumps(qgc_plan([nested], home=(1, 1, 0)))
        except RecursionError:
            continue
        p = c.file("deepitems.plan", text)
        c.add(f".plan complex items nested {depth}", ["simulate", "--policy", "go", "--plan", p], [p])
    others = {
        "truncated": '{"fileType": "Plan", "mission": {',
        "not object": "[1,2,3]",
        "fileType wrong": json.dumps(qgc_plan([wp(1, 1)], file_type="Mission")),
        "fileType number": json.dumps({"fileType": 5, "mission": {}}),
        "no mission": json.dumps({"fileType": "Plan"}),
        "mission array": json.dumps({"fileType": "Plan", "mission": []}),
        "items object": json.dumps({"fileType": "Plan", "mission": {"plannedHomePosition": [1, 1, 0], "items": {}}}),
        "no items": json.dumps({"fileType": "Plan", "mission": {"plannedHomePosition": [1, 1, 0]}}),
        "empty items": json.dumps(qgc_plan([])),
        "only takeoff": json.dumps(qgc_plan([wp(1, 1, 22)])),
        "command wraps to 16": json.dumps(qgc_plan([wp(39.3622, 22.944, 4294967312)])),
        "command huge": json.dumps(qgc_plan([wp(39.3622, 22.944, 18446744073709551615)])),
        "command float": json.dumps(qgc_plan([wp(39.3622, 22.944, 16.0)])),
        "params short": json.dumps(qgc_plan([{"type": "SimpleItem", "command": 16, "params": [1, 2]}])),
        "unknown type": json.dumps(qgc_plan([{"type": "Weird"}])),
        "complex without items": json.dumps(qgc_plan([{"type": "ComplexItem", "complexItemType": 7}])),
        "90 deg away": json.dumps(qgc_plan([wp(0, 90)], home=(0, 0, 0))),
        "antipode": json.dumps(qgc_plan([wp(-39.3617, -157.056)])),
        "home short": json.dumps({"fileType": "Plan", "mission": {"plannedHomePosition": [1], "items": []}}),
        "bom garbage": "\ufeff{nope}",
        "many pois": json.dumps(qgc_plan([wp(39.3617 + i * 1e-6, 22.944) for i in range(10001)])),
        "number overflow in unused field": '{"fileType":"Plan","x":1e99999,"mission":{}}',
        "invalid utf8": b'{"fileType":"Plan\xff\xfe","mission":{}}',
    }
    for label, text in others.items():
        p = c.file("m.plan", text, binary=isinstance(text, bytes))
        c.add(f".plan {label}", ["simulate", "--policy", "go", "--plan", p], [p])


WORLD_OK = 'days = 3\ndefault_probability = 0.1\n[regions]\nred = { pois = "21-45" }\n[[rules]]\nregion = "red"\nprobability = 0.6\n'


def world_cases(c):
    texts = {
        "misspelt top key": WORLD_OK.replace("default_probability", "default_probabilty"),
        "unknown section": WORLD_OK + "[mision]\nx = 1\n",
        "unknown rule key": WORLD_OK.replace("probability = 0.6", "probability = 0.6\nhour = 3"),
        "unknown region": WORLD_OK.replace('region = "red"', 'region = "rde"'),
        "days 0": WORLD_OK.replace("days = 3", "days = 0"),
        "days negative": WORLD_OK.replace("days = 3", "days = -1"),
        "days float": WORLD_OK.replace("days = 3", "days = 2.5"),
        "days huge": WORLD_OK.replace("days = 3", "days = 4294967299"),
        "days too many cells": WORLD_OK.replace("days = 3", "days = 100000"),
        "days missing": WORLD_OK.replace("days = 3\n", ""),
        "probability > 1": WORLD_OK.replace("0.6", "1.5"),
        "probability nan": WORLD_OK.replace("0.6", "nan"),
        "probability inf": WORLD_OK.replace("0.6", "inf"),
        "probability string": WORLD_OK.replace("0.6", '"0.6"'),
        "pois wrap": WORLD_OK.replace('"21-45"', '"4294967297-4294967298"'),
        "pois wrap lower": WORLD_OK.replace('"21-45"', '"1-4294967297"'),
        "pois huge int": WORLD_OK.replace('"21-45"', "4294967297"),
        "pois negative": WORLD_OK.replace('"21-45"', '"-5-3"'),
        "pois beyond plan": WORLD_OK.replace('"21-45"', '"45-51"'),
        "pois reversed": WORLD_OK.replace('"21-45"', '"45-21"'),
        "pois text": WORLD_OK.replace('"21-45"', '"a-b"'),
        "pois float": WORLD_OK.replace('"21-45"', "2.5"),
        "pois 64-bit": WORLD_OK.replace('"21-45"', '"1-99999999999999999999"'),
        "hours wrap": WORLD_OK.replace("probability = 0.6", 'probability = 0.6\nhours = "4294967296-4294967297"'),
        "hours 24": WORLD_OK.replace("probability = 0.6", 'probability = 0.6\nhours = "20-24"'),
        "hours int wrap": WORLD_OK.replace("probability = 0.6", "probability = 0.6\nhours = 4294967296"),
        "rule days beyond": WORLD_OK.replace("probability = 0.6", 'probability = 0.6\ndays = "0-3"'),
        "rules not array": 'days = 3\nrules = 5\n',
        "regions not table": 'days = 3\nregions = 5\n',
        "region both": WORLD_OK.replace('{ pois = "21-45" }', '{ pois = "21-45", x_min_m = 0 }'),
        "region rectangle empty": WORLD_OK.replace('{ pois = "21-45" }', '{ x_min_m = 5, x_max_m = 0, y_min_m = 0, y_max_m = 1 }'),
        "region rectangle nan": WORLD_OK.replace('{ pois = "21-45" }', '{ x_min_m = nan, x_max_m = 0, y_min_m = 0, y_max_m = 1 }'),
        "syntax": "days = \n",
        "duplicate key": "days = 3\ndays = 4\n",
        "bom unknown": "\ufeffdayz = 3\n",
        "name not string": 'name = 5\ndays = 3\n',
        "binary": "\x00\x01\x02",
    }
    for label, text in texts.items():
        p = c.file("world.toml", text)
        c.add(f"world {label}", ["simulate", "--policy", "go", "--world", p], [p])
    d = os.path.join(c.tmp, "world_dir.toml")
    os.makedirs(d, exist_ok=True)
    c.add("world is a directory", ["simulate", "--policy", "go", "--world", d], [d])


def params_cases(c):
    lines = {
        "out of range": "WPNAV_SPEED,5\n",
        "nan": "WPNAV_SPEED,nan\n",
        "inf": "WPNAV_SPEED,inf\n",
        "1e999": "WPNAV_SPEED,1e999\n",
        "text": "WPNAV_SPEED,fast\n",
        "no value": "WPNAV_SPEED\n",
        "empty value": "WPNAV_SPEED,\n",
        "no name": ",400\n",
        "huge": "WPNAV_SPEED,1e308\n",
        "negative jerk": "PSC_JERK_XY,-1\n",
        "binary": "\x00\x01\x02\n",
    }
    for bad in BAD_NUMBERS:
        lines[f"accel {bad!r}"] = f"WPNAV_ACCEL,{bad}\n" if bad else "WPNAV_ACCEL,\n"
    for label, text in lines.items():
        p = c.file("v.parm", text)
        c.add(f"params {label}", ["timings", "--params", p], [p])
        p2 = c.file("v.parm", "\ufeff" + text)
        c.add(f"params bom {label}", ["timings", "--params", p2], [p2])
    d = os.path.join(c.tmp, "params_dir.parm")
    os.makedirs(d, exist_ok=True)
    c.add("params is a directory", ["timings", "--params", d], [d])
    c.add("params is a directory (simulate)", ["simulate", "--policy", "go", "--params", d], [d])
    c.add("params missing", ["timings", "--params", os.path.join(c.tmp, "none.parm")], ["none.parm"])


CAL_OK = "kind,leg_m,proc_s,time_s\ntakeoff,10,,10\nland,10,,20\nleg,25,,8\nleg,50,,15\nleg,100,,28\npenalty,50,4,8\npenalty,50,14,15\n"


def calibration_cases(c):
    texts = {
        "header": CAL_OK.replace("kind,leg_m", "kind,legm"),
        "duplicate": CAL_OK + "takeoff,10,,11\n",
        "kind": CAL_OK + "hover,1,,1\n",
        "fields": CAL_OK + "leg,1\n",
        "empty": "",
        "time 1e300": CAL_OK + "leg,200,,1e300\n",
        "leg 1e300": CAL_OK + "leg,1e300,,5\n",
        "leg missing": CAL_OK + "leg,,,5\n",
        "penalty proc missing": CAL_OK + "penalty,50,,5\n",
    }
    for bad in BAD_NUMBERS:
        if bad in ("1e12", "-1e12", "1e308", "-1e308") or bad == "":
            continue
        texts[f"leg {bad!r}"] = CAL_OK + f"leg,{bad},,5\n"
        texts[f"time {bad!r}"] = CAL_OK + f"leg,200,,{bad}\n"
        texts[f"proc {bad!r}"] = CAL_OK + f"penalty,50,{bad},5\n"
    for label, text in texts.items():
        p = c.file("cal.csv", text)
        c.add(f"calibration {label}", ["timings", "--calibration", p], [p])
    d = os.path.join(c.tmp, "cal_dir.csv")
    os.makedirs(d, exist_ok=True)
    c.add("calibration is a directory", ["timings", "--calibration", d], [d])


def experience_cases(c):
    rows = {
        "hour -8": "poi,hour,event\n2,-8,1\n",
        "hour 24": "poi,hour,event\n2,24,1\n",
        "hour wrap": "poi,hour,event\n2,4294967304,1\n",
        "poi 0": "poi,hour,event\n0,8,1\n",
        "poi wrap": "poi,hour,event\n4294967298,8,1\n",
        "poi huge": "poi,hour,event\n99999999999999999999,8,1\n",
        "poi beyond limit": "poi,hour,event\n10001,8,1\n",
        "event 2": "poi,hour,event\n2,8,2\n",
        "event nan": "poi,hour,event\n2,8,nan\n",
        "fields": "poi,hour,event\n2,8\n",
        "header": "poi,hours,event\n2,8,1\n",
        "mission back": "poi,hour,event,mission\n2,8,1,5\n2,8,1,4\n",
        "mission negative": "poi,hour,event,mission\n2,8,1,-1\n",
        "mission huge": "poi,hour,event,mission\n2,8,1,99999999999999999999\n",
        "empty": "",
        "no entries": "poi,hour,event\n",
        "binary": "\x00\xff\n",
    }
    for bad in BAD_COUNTS:
        rows[f"poi {bad!r}"] = f"poi,hour,event\n{bad},8,1\n"
        rows[f"hour {bad!r}"] = f"poi,hour,event\n2,{bad},1\n"
    for label, text in rows.items():
        p = c.file("exp.csv", text)
        c.add(f"experience {label}", ["estimate", "--experience", p, "--regressor", "tree"], [p])
    for bad in ["0-5", "1-2147483647", "1-4294967297", "5-1", "1-99999999999999999999", "a", "", "1-10001"]:
        p = c.file("exp.csv", "poi,hour,event\n2,8,1\n")
        c.add(f"estimate --pois {bad!r}", ["estimate", "--experience", p, "--pois", bad], ["--pois"])
    for bad in ["0-24", "-1-3", "4294967296", "0-4294967296", "x", "3-1"]:
        p = c.file("exp.csv", "poi,hour,event\n2,8,1\n")
        c.add(f"estimate --hours {bad!r}", ["estimate", "--experience", p, "--hours", bad], ["--hours"])


LOG_HEADER = ("plan,fingerprint,day,start_clock_s,end_clock_s,poi,clock_s,hour,decision,event,gain_s,"
              "penalty_s")


def mission_log_cases(c, staygo):
    # A real log to mutate: one simulated mission of the paper plan.
    good = os.path.join(c.tmp, "good_log.csv")
    subprocess.run([staygo, "simulate", "--policy", "go", "--day", "0", "--log", good],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, timeout=GUARD_S)
    lines = open(good).read().splitlines()
    assert lines[0] == LOG_HEADER, lines[0]
    mutations = []
    for col, name in enumerate(LOG_HEADER.split(",")):
        for bad in ["", "nan", "inf", "-1", "4294967296", "99999999999999999999", "1e308", "x"]:
            mutations.append((f"{name} = {bad!r}", col, bad))
    for label, col, bad in mutations:
        f = lines[1].split(",")
        if col in (0, 1) and bad not in ("",):
            continue  # plan name and fingerprint are free text (the fingerprint is checked by record)
        if col == 7 and bad == "x":
            pass
        f[col] = bad
        text = "\n".join([lines[0], ",".join(f)] + lines[2:]) + "\n"
        p = c.file("log.csv", text)
        db = os.path.join(c.tmp, f"store_{c.n}.db")
        c.add(f"mission log {label}", ["record", "--db", db, "--log", p], [p], no_file=db)
    extra = {
        "truncated": "\n".join(lines[:10]) + "\n",
        "header only": lines[0] + "\n",
        "empty": "",
        "bom wrong header": "\ufeffplan,fingerprint\n",
        "day wraps": "\n".join([lines[0]] + [",".join(l.split(",")[:2] + ["4294967296"] + l.split(",")[3:]) for l in lines[1:]]) + "\n",
        "line cut": "\n".join(lines[:5] + [lines[5][:20]] + lines[6:]) + "\n",
    }
    for label, text in extra.items():
        p = c.file("log.csv", text)
        db = os.path.join(c.tmp, f"store_{c.n}.db")
        c.add(f"mission log {label}", ["record", "--db", db, "--log", p], [p], no_file=db)


def trace_cases(c):
    rows = {
        "header": "day,poi,hours,event\n0,1,0,0\n",
        "day wrap": "day,poi,hour,event\n4294967296,1,0,0\n",
        "poi wrap": "day,poi,hour,event\n0,4294967297,0,0\n",
        "hour 24": "day,poi,hour,event\n0,1,24,0\n",
        "event 2": "day,poi,hour,event\n0,1,0,2\n",
        "gap": "day,poi,hour,event\n0,1,0,0\n",
        "twice": "day,poi,hour,event\n" + "".join(f"0,1,{h},0\n" for h in range(24)) + "0,1,3,1\n",
        "huge grid": "day,poi,hour,event\n99999,10000,0,0\n",
        "bom bad header": "\ufeffday,poi\n",
        "plus minus": "day,poi,hour,event\n+-0,1,0,0\n",
        "empty": "",
    }
    for label, text in rows.items():
        p = c.file("trace.csv", text)
        c.add(f"trace {label}", ["simulate", "--policy", "go", "--trace-file", p], [p])


def option_cases(c):
    for bad in BAD_COUNTS:
        if bad not in ("4294967296", "2147483648"):  # valid 64-bit seeds
            c.add(f"traces --seed {bad!r}", ["traces", "--world", "stable", "--seed", bad, "--out", os.path.join(c.tmp, "t.csv")], ["--seed"])
        c.add(f"simulate --trace {bad!r}", ["simulate", "--policy", "go", "--trace", bad], ["--trace"])
        c.add(f"simulate --day {bad!r}", ["simulate", "--policy", "go", "--day", bad], ["--day"])
        c.add(f"reproduce --traces {bad!r}", ["reproduce", "--traces", bad, "--out", os.path.join(c.tmp, "r")], ["--traces"])
        c.add(f"reproduce --jobs {bad!r}", ["reproduce", "--jobs", bad, "--out", os.path.join(c.tmp, "r")], ["--jobs"])
        c.add(f"vehicle --sysid {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", "1", "--sysid", bad], ["--sysid"])
    for bad in ["0-4294967296", "4294967296-4294967297", "-1-3", "5-2", "0-99999999999999999999", "a-b", "", "1.5-2"]:
        c.add(f"run --traces {bad!r}", ["run", "--policy", "go", "--traces", bad, "--csv", os.path.join(c.tmp, "r.csv")], ["--traces"])
        c.add(f"run --days {bad!r}", ["run", "--policy", "go", "--traces", "0", "--days", bad, "--csv", os.path.join(c.tmp, "r.csv")], ["--days"])
    for bad in ["-1", "nan", "inf", "-inf", "1e999", "x", "", "1e308"]:
        c.add(f"vehicle --duration {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", bad], ["--duration"])
        c.add(f"vehicle --speedup {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", "1", "--speedup", bad], ["--speedup"])
        if bad != "-1":  # 1 m below sea level is a place
            c.add(f"vehicle --home-alt {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", "1", "--home-alt", bad], ["--home-alt"])
        c.add(f"fly --telemetry-rate {bad!r}", ["fly", "--connect", "tcp:127.0.0.1:9", "--telemetry-rate", bad], ["--telemetry-rate"])
    for bad in ["91,0", "0,181", "nan,0", "0,inf", "1", "a,b", "1e999,0"]:
        c.add(f"vehicle --home {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", "1", "--home", bad], ["--home"])
    for bad in ["0", "-5", "nan", "inf", "1e999", "1e12", "a", ",", "5,,6"]:
        c.add(f"calibrate --legs {bad!r}", ["calibrate", "--connect", "tcp:127.0.0.1:9", "--legs", bad], ["--legs"])
    for bad in ["trace:4294967296:0", "trace:0:4294967296", "trace:-1:0", "trace:x:0", "nope"]:
        c.add(f"fly --events {bad!r}", ["fly", "--connect", "tcp:127.0.0.1:9", "--events", bad], ["--events"])


def setup_cases(c, source):
    """The paper setup (config/paper.toml) with one value of the wrong TOML type: a number where a
    list is expected (issue 25.8: memories = 12 was once accepted), text where a number is."""
    with open(os.path.join(source, "config", "paper.toml"), encoding="utf-8") as f:
        paper = f.read().splitlines()
    swaps = {
        "memories": ["12", "inf", '"8"', "[[8]]", "{ h = 8 }"],
        "proc_times_s": ["2", '"2"', "[2, [4]]"],
        "traces": ['"20"', "[20]", "20.5"],
        "proc_time_s": ['"10"', "[10]"],
    }
    sections = {"memories": "experiments", "proc_times_s": "experiments", "traces": "experiments",
                "proc_time_s": "mission"}
    for key, values in swaps.items():
        at = next(i for i, line in enumerate(paper) if line.startswith(key + " ="))
        for value in values:
            lines = list(paper)
            lines[at] = f"{key} = {value}"
            p = c.file("setup.toml", "\n".join(lines) + "\n")
            c.add(f"reproduce --setup {key} = {value}",
                  ["reproduce", "--setup", p, "--out", os.path.join(c.tmp, "r")],
                  [f"{sections[key]}.{key}"])


def run_case(staygo, label, argv, names, no_file, cwd):
    try:
        r = subprocess.run([staygo] + argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, timeout=GUARD_S, cwd=cwd)
    except subprocess.TimeoutExpired:
        return f"no answer within {GUARD_S} s (a hang)"
    err = r.stderr.decode("utf-8", "replace")
    lines = err.splitlines()
    if r.returncode < 0:
        return f"killed by signal {-r.returncode}; stderr: {err[:300]!r}"
    if r.returncode != 2:
        return f"exit status {r.returncode}, expected 2; stderr: {err[:300]!r}"
    if len(lines) != 1:
        return f"{len(lines)} stderr lines, expected 1: {err[:400]!r}"
    line = lines[0]
    if not any(n in line or os.path.basename(n) in line for n in names):
        return f"stderr does not name {names}: {line!r}"
    for text in LIBRARY_TEXT:
        if text in line:
            return f"library text {text!r} reaches the user: {line!r}"
    if no_file and os.path.exists(no_file):
        return f"{no_file} was created by a refused command"
    return None


def main():
    staygo, source = os.path.abspath(sys.argv[1]), sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="staygo-adversarial-")
    try:
        c = Cases(tmp)
        plan_csv_cases(c)
        plan_wpl_cases(c)
        plan_json_cases(c)
        world_cases(c)
        params_cases(c)
        calibration_cases(c)
        experience_cases(c)
        mission_log_cases(c, staygo)
        trace_cases(c)
        option_cases(c)
        setup_cases(c, source)
        if "--list" in sys.argv:
            for label, argv, _, _ in c.items:
                print(label, "::", " ".join(argv))
            return 0
        # A few cases at a time: each is one short process (or a refusal within the guard).
        with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
            problems = list(pool.map(lambda case: run_case(staygo, *case, tmp), c.items))
        failures = [f"{case[0]}: {p}" for case, p in zip(c.items, problems) if p]
        print(f"{len(c.items)} malformed inputs, {len(failures)} not refused properly")
        for f in failures:
            print("  FAIL", f)
        return 1 if failures else 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
