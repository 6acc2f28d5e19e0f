#!/usr/bin/env python3
"""A second adversarial sweep, held out from adversarial_inputs.py: other malformed files and
options of the same kinds (setup TOMLs, day-schedule worlds, plans in other shapes, every
ArduPilot parameter, line endings and encodings, every time, clock, count and name option of
every command). More than a thousand cases, none of them in the first sweep.

Each case must be refused as bad input, as adversarial_inputs.py checks it: exit status 2, no
signal, exactly one line on stderr naming the file (its path) or the option, no C++ library
text, no hang (a generous per-case guard, not a timing assertion).

Usage: adversarial_heldout.py STAYGO_BINARY SOURCE_DIR [--list]
"""
import concurrent.futures
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import adversarial_inputs  # noqa: E402  (the same checks and runner)
from adversarial_inputs import run_case  # noqa: E402


class Cases(adversarial_inputs.Cases):
    def file(self, name, content, binary=False):
        return super().file(name, content, binary or isinstance(content, bytes))

NOT_FINITE = ["nan", "-nan", "inf", "+inf", "-inf", "1e400", "-1e400", "infinity", "NAN"]
NOT_NUMBERS = ["x", "1,5", "1 5", "0b11", "1e+", ".", "-", "5m", "\u22125", "\u0665"]
WRAPS = ["4294967297", "4294967296", "-4294967295", "18446744073709551617", "9223372036854775808",
         "-9223372036854775809", "340282366920938463463374607431768211456"]


def variants(name):
    """Typos of a key: a letter dropped, two swapped, one doubled, the case changed."""
    out = set()
    if len(name) > 3:
        out.add(name[:-1])
        out.add(name[1:])
        i = len(name) // 2
        out.add(name[:i] + name[i + 1] + name[i] + name[i + 2:])
        out.add(name[:i] + name[i] + name[i:])
    out.add(name.upper())
    out.add(name + "s" if not name.endswith("s") else name[:-1] + "z")
    out.discard(name)
    return sorted(out)


# ---- the setup TOML (reproduce --setup, bench --setup) --------------------------------------

def setup_cases(c, src):
    paper = open(os.path.join(src, "config", "paper.toml")).read()
    lines = paper.splitlines()

    def add(label, text, command="reproduce"):
        p = c.file("setup.toml", text)
        argv = [command, "--setup", p, "--out", os.path.join(c.tmp, f"out_{c.n}")]
        if command == "reproduce":
            argv += ["--no-figures", "--quiet"]
        else:
            argv += ["--no-figures", "--quiet", "--traces", "1", "--days", "2"]
        c.add(f"setup {label}", argv, [p])

    def replace_value(key, value):
        out = []
        done = False
        for line in lines:
            stripped = line.split("#")[0].strip()
            if not done and stripped.startswith(key + " ") and "=" in stripped:
                out.append(f"{key} = {value}")
                done = True
            else:
                out.append(line)
        assert done, key
        return "\n".join(out) + "\n"

    numeric = ["sense_time_s", "proc_time_s", "action_time_s", "op_time_s",
               "convergence_ri_percent"]
    for key in numeric:
        for bad in NOT_FINITE:
            add(f"{key} = {bad}", replace_value(key, bad))
        for bad in ["-1", "-0.5", '"10"', "true", "[]", "{}", "1e308", "2026-01-01"]:
            add(f"{key} = {bad}", replace_value(key, bad), "bench" if key == "op_time_s" else "reproduce")
    # 2^63-1 is a valid seed (the store and TOML keep 64-bit integers): only a bad traces count.
    for key in ["traces", "seed"]:
        for bad in ["2.5", "-1", '"20"', "true", "nan", "inf", "1e3"] + (
                ["0", "4294967297", "0x7fffffffffffffff", "9223372036854775807"]
                if key == "traces" else ["-5"]):
            add(f"{key} = {bad}", replace_value(key, bad))
    for key, bads in {
        "plan": ['"no-such-plan.csv"', "5", '""', '"paperr"'],
        "profile": ['"guide"', '"AUTO "', "1", '""'],
        "regressor": ['"tre"', '"forest"', "3", '""'],
        # A whole number is a valid H (memory = 12 as "12"): not among the bad ones.
        "memory": ['"0"', '"-1"', '"abc"', '"4294967308"', '"nan"', '"1.5"', '""', '"infinity"'],
        "reset": ['"reset3"', '"rest1"', "1", '""'],
        "stable": ['"stabel"', '"no-such-world.toml"', "1"],
        "changing": ['"chaging"', "[]"],
        "calibration": ['"no-such-table.csv"', "3"],
    }.items():
        for bad in bads:
            add(f"{key} = {bad}", replace_value(key, bad))
    for key, bads in {
        "memories": ['["8", "0"]', '["8", "x"]', '"8"', '["4294967304"]', "[]", '["-3"]'],
        "proc_times_s": ["[2, nan]", "[2, inf]", "[2, -4]", '["2"]', "2", "[]", "[1e400]", "[[2]]"],
    }.items():
        for bad in bads:
            add(f"{key} = {bad}", replace_value(key, bad))
    # Every key misspelt, in its section.
    for line in lines:
        stripped = line.split("#")[0].strip()
        if "=" in stripped and not stripped.startswith("["):
            key = stripped.split("=")[0].strip()
            if key in ("name", "start", "boundary") or key.isupper():
                continue
            for typo in variants(key)[:3]:
                add(f"key {key} -> {typo}", paper.replace(f"\n{key} ", f"\n{typo} ", 1))
    for section in ["mission", "flight", "worlds", "learning", "experiments", "flight.params"]:
        for typo in variants(section.split(".")[-1])[:2]:
            renamed = section.rsplit(".", 1)[0] + "." + typo if "." in section else typo
            add(f"section [{section}] -> [{renamed}]", paper.replace(f"[{section}]", f"[{renamed}]", 1))
    # Flight parameters: unknown names, bad values.
    for name in ["WPNAV_SPEED", "WPNAV_ACCEL_Z", "LAND_SPEED", "STAYGO_ARRIVAL_RADIUS",
                 "STAYGO_TAKEOFF_DELAY"]:
        for bad in ["nan", "inf", "-1", '"400"', "1e308", "0"]:
            if name.startswith("STAYGO_TAKEOFF") and bad == "0":
                continue  # no delay is a vehicle
            add(f"params {name} = {bad}", replace_value(name, bad))
        add(f"params {name} misspelt", paper.replace(f"\n{name} ", f"\n{name}X ", 1))
    add("params unknown", paper.replace("[flight.params]", "[flight.params]\nWPNAV_SPEEDD = 400", 1))
    # Scenarios.
    scen = paper[paper.index("[[scenario]]"):paper.index("[learning]")]
    for label, new in {
        "duplicate name": scen + '[[scenario]]\nname = "out"\nstart = "09:00"\n',
        "unknown key": scen.replace('start = "08:00"', 'start = "08:00"\nduration = 5'),
        "misspelt key": scen.replace('boundary = "12:00"', 'boundery = "12:00"'),
        "start and boundary": scen.replace('start = "08:00"', 'start = "08:00"\nboundary = "12:00"'),
        # The whole line (paper.toml comments it): a scenario with neither start nor boundary.
        "neither": "".join(l for l in scen.splitlines(True) if not l.startswith('start = "08:00"')),
        "no name": scen.replace('name = "out"\n', ""),
        "name empty": scen.replace('name = "out"', 'name = ""'),
        "name number": scen.replace('name = "out"', "name = 5"),
        "start 25:00": scen.replace("08:00", "25:00"),
        "start 08:60": scen.replace("08:00", "08:60"),
        "start 8": scen.replace('"08:00"', '"8"'),
        "start -1:00": scen.replace("08:00", "-1:00"),
        "start 08:00:61": scen.replace("08:00", "08:00:61"),
        "start number": scen.replace('"08:00"', "800"),
        "start nan": scen.replace("08:00", "nan"),
        "start 4294967304:00": scen.replace("08:00", "4294967304:00"),
        "start 08:00x": scen.replace("08:00", "08:00x"),
        "boundary 24:00": scen.replace("12:00", "24:00"),
        "boundary 99999999999999999999:00": scen.replace("12:00", "99999999999999999999:00"),
        "scenario a table": "[scenario]\nname = \"out\"\nstart = \"08:00\"\n",
        "scenario string": 'scenario = "out"\n',
    }.items():
        add(f"scenario {label}", paper.replace(scen, new))
    # Encodings and shapes.
    add("BOM then a typo", "\ufeff" + paper.replace("[mission]", "[mision]"))
    add("CRLF then a typo", paper.replace("\n", "\r\n").replace("proc_time_s", "proc_time"))
    add("binary", "\x00\x01\x02\x03")
    add("invalid UTF-8", b'[mission]\nplan = "\xff\xfe"\n')
    add("syntax", paper.replace("proc_time_s = 10.0", "proc_time_s = = 10.0"))
    add("duplicate key", paper.replace("proc_time_s = 10.0", "proc_time_s = 10.0\nproc_time_s = 8.0"))
    add("empty", "")
    add("no scenario", paper.replace(scen, ""))
    d = os.path.join(c.tmp, "setup_dir.toml")
    os.makedirs(d, exist_ok=True)
    c.add("setup is a directory", ["reproduce", "--setup", d, "--out", os.path.join(c.tmp, "o")], [d])


# ---- day-schedule worlds ----------------------------------------------------------------

def schedule_cases(c, src):
    seasonal = open(os.path.join(src, "config", "worlds", "seasonal.toml")).read()

    def add(label, text):
        p = c.file("sched.toml", text)
        c.add(f"schedule world {label}", ["simulate", "--policy", "go", "--world", p, "--day", "3"], [p])

    for bad in NOT_FINITE + ["2.5", "-1", "0", '"14"', "true"] + WRAPS:
        add(f"period_days = {bad}", seasonal.replace("period_days = 14", f"period_days = {bad}"))
    for bad in ['"spline"', '"Cosine"', '"cosin"', '"linera"', '""', "1", "[]"]:
        add(f"interpolation = {bad}", seasonal.replace('interpolation = "cosine"', f"interpolation = {bad}"))
    for bad in NOT_FINITE + ["2.5", "-1", "14", "0", '"7"'] + WRAPS:
        add(f"keyframe day = {bad}", seasonal.replace("day = 7", f"day = {bad}"))
    for bad in NOT_FINITE + ["1.5", "-0.1", '"0.6"', "[]"]:
        add(f"keyframe probability = {bad}", seasonal.replace("probability = 0.6", f"probability = {bad}", 1))
    for bad in ['"12-24"', '"-1-3"', '"4294967308-4294967309"', '"15-12"', "24", "[1.5]", '"a"']:
        add(f"keyframe hours = {bad}", seasonal.replace('hours = "12-15"', f"hours = {bad}", 1))
    for bad in ['"grene"', '"blue"', "5", '""']:
        add(f"keyframe region = {bad}", seasonal.replace('region = "green"', f"region = {bad}", 1))
    for key in ["interpolation", "period_days"]:
        for typo in variants(key):
            add(f"schedule key {typo}", seasonal.replace(key, typo, 1))
    for typo in variants("keyframes") + ["keyframe"]:
        add(f"section [[{typo}]]", seasonal.replace("[[keyframes]]", f"[[{typo}]]"))
    for typo in variants("schedule"):
        add(f"section [{typo}]", seasonal.replace("[schedule]", f"[{typo}]"))
    add("keyframe days in a rule", seasonal.replace('hours = "12-15"\nprobability = 0.6', 'hours = "12-15"\nprobability = 0.6\ndays = "0-3"', 1))
    add("keyframe unknown key", seasonal.replace("day = 7", "day = 7\ncolour = \"red\""))
    add("keyframe rules not an array", seasonal.replace("[[keyframes]]\nday = 7", "[[keyframes]]\nday = 7\nrules = 5"))
    add("keyframe day missing", seasonal.replace("day = 7\n", ""))
    add("keyframe days decrease", seasonal.replace("day = 0", "day = 9"))
    add("keyframes a table", seasonal.replace("[[keyframes]]\nday = 0", "[keyframes]\nday = 0", 1))
    add("schedule a string", seasonal.replace("[schedule]\ninterpolation = \"cosine\"\nperiod_days = 14", "schedule = \"cosine\""))
    add("schedule without keyframes", seasonal[:seasonal.index("[[keyframes]]")])
    add("period shorter than the keyframes", seasonal.replace("period_days = 14", "period_days = 7"))
    add("CRLF typo", seasonal.replace("\n", "\r\n").replace("interpolation", "interpolaton"))
    add("BOM typo", "\ufeff" + seasonal.replace("[schedule]", "[schedul]"))


# ---- plain worlds: shapes the first sweep does not try -----------------------------------

def world_cases(c):
    base = 'days = 3\ndefault_probability = 0.1\n[regions]\nred = { pois = "21-45" }\n[[rules]]\nregion = "red"\nprobability = 0.6\n'
    texts = {}
    for bad in ["[1, 2.5]", "[0]", "[51]", "[-1]", "[4294967297]", '["1", 0]', "[[1]]", '"1,,2"',
                '"1-"', '"-"', '" "', '"1-2-3"', '"1 - 2 x"', "[]", '""', "true"]:
        texts[f"region pois = {bad}"] = base.replace('"21-45"', bad)
    for bad in ["[24]", "[-1]", "[1.5]", '"0-23,24"', "[4294967296]"]:
        texts[f"rule hours = {bad}"] = base.replace("probability = 0.6", f"probability = 0.6\nhours = {bad}")
    for bad in ["[3]", "[-1]", '"0-1e3"', "[4294967296]", '"2-1"']:
        texts[f"rule days = {bad}"] = base.replace("probability = 0.6", f"probability = 0.6\ndays = {bad}")
    for bad in NOT_FINITE + ["-0.01", "1.0000001", '"x"', "[0.5]"]:
        texts[f"default_probability = {bad}"] = base.replace("default_probability = 0.1", f"default_probability = {bad}")
    for k in ["x_min_m", "x_max_m", "y_min_m", "y_max_m"]:
        for bad in ["nan", "inf", '"0"', "1e400"]:
            rect = {"x_min_m": "0", "x_max_m": "500", "y_min_m": "0", "y_max_m": "500"}
            rect[k] = bad
            body = ", ".join(f"{a} = {b}" for a, b in rect.items())
            texts[f"rectangle {k} = {bad}"] = base.replace('{ pois = "21-45" }', "{ " + body + " }")
    texts["rectangle missing y"] = base.replace('{ pois = "21-45" }', "{ x_min_m = 0, x_max_m = 5 }")
    texts["rectangle unknown key"] = base.replace('{ pois = "21-45" }', '{ pois = "21-45", radius_m = 5 }')
    texts["region a number"] = base.replace('red = { pois = "21-45" }', "red = 5")
    texts["rule pois and region"] = base.replace('region = "red"', 'region = "red"\npois = "1-2"')
    texts["rule region typo"] = base.replace('region = "red"', 'regoin = "red"')
    texts["rules table not array"] = base.replace("[[rules]]", "[rules]")
    texts["name typo"] = "nmae = \"w\"\n" + base
    texts["days 1e400"] = base.replace("days = 3", "days = 1e400")
    texts["days nan"] = base.replace("days = 3", "days = nan")
    texts["days string"] = base.replace("days = 3", 'days = "3"')
    texts["days 10001 x 50 POIs"] = base.replace("days = 3", "days = 99999")
    texts["CRLF typo"] = base.replace("\n", "\r\n").replace("probability = 0.6", "probabilty = 0.6")
    texts["UTF-16"] = "\ufeffdays = 3\n".encode("utf-16")
    texts["invalid UTF-8"] = b'name = "\xc3\x28"\ndays = 3\n'
    texts["NUL inside"] = "days = 3\x00\n"
    texts["only comments"] = "# nothing\n"
    for label, text in texts.items():
        p = c.file("w.toml", text)
        c.add(f"world {label}", ["run", "--policy", "go", "--world", p, "--traces", "0-0", "--csv", os.path.join(c.tmp, "r.csv")], [p])


# ---- plans ----------------------------------------------------------------------------------

def plan_cases(c):
    def add(label, name, text, binary=False):
        p = c.file(name, text, binary)
        c.add(f"plan {label}", ["advise", "--db", os.path.join(c.tmp, "none.db"), "--plan", p, "--start", "08:00"], [p])

    for x in ["100001", "-100001", "70711,70711", "0,100000.5", "1e15", "-0"]:
        row = x if "," in x else f"{x},0"
        if row == "-0,0":
            row = "0,0"  # home again (a POI on home): allowed, skip the number itself
            continue
        add(f"csv POI at {row}", "plan.csv", f"x_m,y_m\n0,0\n50,0\n{row}\n")
    add("csv home far away", "plan.csv", "x_m,y_m\n200001,0\n200001,10\n")
    for bad in NOT_FINITE + NOT_NUMBERS + ["0x10", "1e", "1..5", "+"]:
        add(f"csv x = {bad!r}", "plan.csv", f"x_m,y_m\n0,0\n{bad},0\n")
    for label, text in {
        "CRLF bad": "x_m,y_m\r\n0,0\r\nx,1\r\n",
        "tabs": "x_m\ty_m\n0\t0\n1\t1\n",
        "semicolons": "x_m;y_m\n0;0\n1;1\n",
        "header uppercase": "X_M,Y_M\n0,0\n1,1\n",
        "header reversed": "y_m,x_m\n0,0\n1,1\n",
        "header twice": "x_m,y_m\nx_m,y_m\n0,0\n1,1\n",
        "quoted numbers": 'x_m,y_m\n"0","0"\n"1","1"\n',
        "trailing comma": "x_m,y_m\n0,0,\n1,1,\n",
        "comments only": "# a\n# b\n",
        "10001 POIs": "x_m,y_m\n0,0\n" + "".join(f"{i % 100},{i // 100}\n" for i in range(10001)),
        "UTF-16": "x_m,y_m\n0,0\n1,1\n".encode("utf-16"),
        "NUL": "x_m,y_m\n0,0\n1\x00,1\n",
    }.items():
        add(f"csv {label}", "plan.csv", text)

    def wpl(rows):
        return "QGC WPL 110\n" + "".join("\t".join(str(v) for v in r) + "\n" for r in rows)

    home = [0, 1, 0, 16, 0, 0, 0, 0, 39.3617, 22.944, 0, 1]

    def wp(i, lat, lon, frame=3, cmd=16):
        return [i, 0, frame, cmd, 0, 0, 0, 0, lat, lon, 10, 1]

    for lat, lon, label in [(40.3617, 22.944, "111 km north"), (39.3617, 24.2, "108 km east"),
                            (90.0000001, 22.944, "lat 90.0000001"), (39.3617, 180.0001, "lon 180.0001"),
                            (-39.3617, 22.944, "other hemisphere"), (39.3617, -157.056, "half a turn")]:
        add(f"wpl POI {label}", "p.waypoints", wpl([home, wp(1, lat, lon)]))
    for field, bads in {2: ["4294967299", "-1", "2.5", "x", "nan"], 3: ["4294967312", "-16", "16.5", "nan", "x"],
                        0: ["-1", "1.0", "x", "18446744073709551617"]}.items():
        for bad in bads:
            row = wp(1, 39.3622, 22.944)
            row[field] = bad
            add(f"wpl field {field} = {bad}", "p.waypoints", wpl([home, row]))
    for bad in NOT_FINITE + NOT_NUMBERS:
        row = wp(1, 39.3622, 22.944)
        row[8] = bad
        add(f"wpl lat = {bad!r}", "p.waypoints", wpl([home, row]))
    for label, text in {
        "CRLF bad": wpl([home, wp(1, "x", 22.944)]).replace("\n", "\r\n"),
        "header lowercase": wpl([home, wp(1, 39.3622, 22.944)]).replace("QGC WPL 110", "qgc wpl 110"),
        "header trailing text": wpl([home, wp(1, 39.3622, 22.944)]).replace("QGC WPL 110", "QGC WPL 110 x"),
        "duplicate index": wpl([home, wp(1, 39.3622, 22.944), wp(1, 39.3623, 22.944)]),
        "home not first": wpl([wp(1, 39.3622, 22.944), home]),
        "10001 POIs": wpl([home] + [wp(i + 1, 39.3617 + (i % 100) * 1e-5, 22.944 + (i // 100) * 1e-5) for i in range(10001)]),
        "binary": "QGC WPL 110\n\x00\x01\x02\n",
    }.items():
        add(f"wpl {label}", "p.waypoints", text)

    def qgc(items, home_pos=(39.3617, 22.944, 0), **extra):
        doc = {"fileType": "Plan", "version": 1, "mission": {"plannedHomePosition": list(home_pos), "items": items}}
        doc.update(extra)
        return doc

    def item(lat, lon, command=16, **kw):
        d = {"type": "SimpleItem", "command": command, "params": [0, 0, 0, 0, lat, lon, 10]}
        d.update(kw)
        return d

    for lat, lon, label in [(40.3617, 22.944, "111 km north"), (39.3617, 24.2, "108 km east"),
                            (-39.3617, -157.056, "antipode")]:
        add(f".plan POI {label}", "m.plan", json.dumps(qgc([item(lat, lon)])))
    for bad in ['"16"', "16.5", "-16", "4294967312", "null", "[16]", "1e400"]:
        add(f".plan command = {bad}", "m.plan", json.dumps(qgc([item(39.3622, 22.944)])).replace('"command": 16', f'"command": {bad}'))
    for bad in ["null", '"x"', "[1,2,3,4]", "{}", "5", '[0,0,0,0,"39",22.9,10]', "[0,0,0,0,null,22.9,10]",
                "[0,0,0,0,1e400,22.9,10]", "[0,0,0,0,NaN,22.9,10]", "[0,0,0,0,39.36,Infinity,10]"]:
        text = json.dumps(qgc([item(39.3622, 22.944)]))
        text = text.replace('"params": [0, 0, 0, 0, 39.3622, 22.944, 10]', f'"params": {bad}')
        add(f".plan params = {bad}", "m.plan", text)
    for bad in ["[39.36]", "[]", "null", '"here"', "[91, 0, 0]", "[0, 181, 0]", "[NaN, 0, 0]", "{}"]:
        text = json.dumps(qgc([item(39.3622, 22.944)])).replace("[39.3617, 22.944, 0]", bad)
        add(f".plan home = {bad}", "m.plan", text)
    for depth in (64, 65, 66, 100, 1000, 20000):
        add(f".plan objects nested {depth}", "m.plan", '{"fileType":"Plan","x":' + '{"a":' * depth + "1" + "}" * depth + "}")
        add(f".plan arrays in params nested {depth}", "m.plan",
            json.dumps(qgc([item(39.3622, 22.944)])).replace('"params": [0, ', '"params": [' + "[" * depth + "]" * depth + ", ", 1))
    for label, text in {
        "fileType lowercase": json.dumps(qgc([item(39.3622, 22.944)])).replace('"Plan"', '"plan"'),
        "fileType missing": json.dumps({"mission": {"plannedHomePosition": [1, 1, 0], "items": [item(1, 1.0001)]}}),
        "items null": json.dumps(qgc(None)),
        "item a number": json.dumps(qgc([5])),
        "item type missing": json.dumps(qgc([{"command": 16, "params": [0, 0, 0, 0, 39.3622, 22.944, 10]}])),
        "complex Items not array": json.dumps(qgc([{"type": "ComplexItem", "Items": 5}])),
        "trailing garbage": json.dumps(qgc([item(39.3622, 22.944)])) + " x",
        "two documents": json.dumps(qgc([item(39.3622, 22.944)])) * 2,
        "comments": "// c\n" + json.dumps(qgc([item(39.3622, 22.944)])),
        "single quotes": json.dumps(qgc([item(39.3622, 22.944)])).replace('"', "'"),
        "10001 POIs": json.dumps(qgc([item(39.3617 + (i % 100) * 1e-5, 22.944 + (i // 100) * 1e-5) for i in range(10001)])),
        "UTF-16": json.dumps(qgc([item(39.3622, 22.944)])).encode("utf-16"),
        "a huge string": '{"fileType":"Plan","x":"' + "a" * 2_000_000 + '"}',
    }.items():
        add(f".plan {label}", "m.plan", text)
    big = os.path.join(c.tmp, "huge.csv")
    with open(big, "w") as f:
        f.write("x_m,y_m\n0,0\n")
        f.write("1,1\n" * (20 << 20))  # 80 MB: beyond the input size limit
    c.add("plan larger than the input limit", ["simulate", "--policy", "go", "--plan", big], [big])
    for target in ["/dev/null", "/proc/self/status"]:
        c.add(f"plan is {target}", ["simulate", "--policy", "go", "--plan", target], [target])


# ---- ArduPilot parameter files: every name ----------------------------------------------

PARAMS = ["WPNAV_SPEED", "WPNAV_ACCEL", "WPNAV_JERK", "PSC_JERK_XY", "WPNAV_SPEED_UP",
          "WPNAV_SPEED_DN", "WPNAV_ACCEL_Z", "PSC_JERK_Z", "LAND_SPEED", "LAND_ALT_LOW",
          "STAYGO_MISSION_ALT", "STAYGO_ARRIVAL_RADIUS", "STAYGO_ARRIVAL_SPEED"]


def params_cases(c):
    for name in PARAMS:
        if name == "WPNAV_ACCEL":
            continue  # the first sweep's
        for bad in NOT_FINITE + ["-1", "x", "1e308", ""]:
            sep = "," if len(bad) % 2 == 0 else " "
            p = c.file("p.parm", f"{name}{sep}{bad}\n")
            c.add(f"params {name}{sep!r}{bad!r}", ["simulate", "--policy", "go", "--params", p], [p])
    for label, text in {
        "CRLF bad": "WPNAV_SPEED,400\r\nWPNAV_ACCEL,x\r\n",
        "three fields": "WPNAV_SPEED,400,1\n",
        "tab separated bad": "WPNAV_SPEED\tnan\n",
        "duplicate with a bad second": "WPNAV_SPEED,400\nWPNAV_SPEED,-400\n",
        "UTF-16": "WPNAV_SPEED,400\n".encode("utf-16"),
        "NUL in value": "WPNAV_SPEED,40\x000\n",
        "value with unit": "WPNAV_SPEED,400cm/s\n",
        "hex": "WPNAV_SPEED,0x190\n",
    }.items():
        p = c.file("p.parm", text)
        c.add(f"params {label}", ["timings", "--params", p], [p])


# ---- calibration, experience, traces: other shapes ----------------------------------------

def table_cases(c):
    cal = "kind,leg_m,proc_s,time_s\ntakeoff,10,,10\nland,10,,20\nleg,25,,8\nleg,50,,15\nleg,100,,28\npenalty,50,4,8\npenalty,50,14,15\n"
    for label, text in {
        "CRLF bad": cal.replace("\n", "\r\n").replace("leg,25,,8", "leg,25,,x"),
        "negative time": cal.replace("leg,25,,8", "leg,25,,-8"),
        "zero leg": cal.replace("leg,25,,8", "leg,0,,8"),
        "negative leg": cal.replace("leg,25,,8", "leg,-25,,8"),
        "negative proc": cal.replace("penalty,50,4,8", "penalty,50,-4,8"),
        "proc on a leg": cal.replace("leg,25,,8", "leg,25,3,8"),
        "duplicate penalty": cal + "penalty,50,4,9\n",
        "duplicate leg": cal + "leg,50,,16\n",
        "header uppercase": cal.replace("kind,leg_m,proc_s,time_s", "KIND,LEG_M,PROC_S,TIME_S"),
        "header only": "kind,leg_m,proc_s,time_s\n",
        "kind uppercase": cal.replace("takeoff", "TAKEOFF"),
        "time 1e400": cal.replace("leg,25,,8", "leg,25,,1e400"),
        "time nan": cal.replace("land,10,,20", "land,10,,nan"),
        "leg wraps": cal.replace("leg,25,,8", "leg,4294967321,,8"),
        "UTF-16": cal.encode("utf-16"),
    }.items():
        p = c.file("cal.csv", text)
        c.add(f"calibration {label}", ["run", "--policy", "go", "--calibration", p, "--traces", "0-0", "--csv", os.path.join(c.tmp, "r.csv")], [p])
    for label, text in {
        "CRLF bad": "poi,hour,event\r\n2,8,x\r\n",
        "five columns": "poi,hour,event,mission,extra\n2,8,1,0,0\n",
        "header reordered": "hour,poi,event\n8,2,1\n",
        "event -1": "poi,hour,event\n2,8,-1\n",
        "event 0.5": "poi,hour,event\n2,8,0.5\n",
        "event true": "poi,hour,event\n2,8,true\n",
        "event 4294967297": "poi,hour,event\n2,8,4294967297\n",
        "mission 1.5": "poi,hour,event,mission\n2,8,1,1.5\n",
        "mission wraps": "poi,hour,event,mission\n2,8,1,4294967296\n2,8,1,1\n",
        "hour 8.0": "poi,hour,event\n2,8.0,1\n",
        "poi 2x": "poi,hour,event\n2x,8,1\n",
        "UTF-16": "poi,hour,event\n2,8,1\n".encode("utf-16"),
        "NUL": "poi,hour,event\n2,8\x00,1\n",
    }.items():
        p = c.file("exp.csv", text)
        c.add(f"experience {label}", ["estimate", "--experience", p], [p])
    for bad in ["0", "-1", "x", "nan", "1.5", "4294967308", "99999999999999999999", ""]:
        p = c.file("exp.csv", "poi,hour,event\n2,8,1\n")
        c.add(f"estimate --memory {bad!r}", ["estimate", "--experience", p, "--memory", bad], ["--memory"])
    for bad in ["tre", "Tree", "", "forest", "bayes "]:
        p = c.file("exp.csv", "poi,hour,event\n2,8,1\n")
        c.add(f"estimate --regressor {bad!r}", ["estimate", "--experience", p, "--regressor", bad], ["--regressor"])
    for label, text in {
        "CRLF bad": "day,poi,hour,event\r\n0,1,0,x\r\n",
        "event -1": "day,poi,hour,event\n0,1,0,-1\n",
        "event 0.5": "day,poi,hour,event\n0,1,0,0.5\n",
        "day -1": "day,poi,hour,event\n-1,1,0,0\n",
        "day 1e3": "day,poi,hour,event\n1e3,1,0,0\n",
        "poi 0": "day,poi,hour,event\n0,0,0,0\n",
        "poi 51": "day,poi,hour,event\n0,51,0,0\n",
        "hour -1": "day,poi,hour,event\n0,1,-1,0\n",
        "hour nan": "day,poi,hour,event\n0,1,nan,0\n",
        "three columns": "day,poi,hour\n0,1,0\n",
        "UTF-16": "day,poi,hour,event\n0,1,0,0\n".encode("utf-16"),
        "header only": "day,poi,hour,event\n",
    }.items():
        p = c.file("trace.csv", text)
        c.add(f"trace {label}", ["run", "--policy", "go", "--trace-file", p, "--csv", os.path.join(c.tmp, "r.csv")] if False else
              ["simulate", "--policy", "wait", "--trace-file", p], [p])


# ---- options --------------------------------------------------------------------------------

def option_cases(c):
    out = os.path.join(c.tmp, "o.csv")
    time_opts = {"--proc-time": ["simulate", "--policy", "go"], "--sense-time": ["simulate", "--policy", "go"],
                 "--action-time": ["simulate", "--policy", "go"], "--op-time": ["simulate", "--policy", "learned"]}
    for opt, cmd in time_opts.items():
        for bad in NOT_FINITE + NOT_NUMBERS + ["-1", "-0.001", "1e308", ""]:
            c.add(f"simulate {opt} {bad!r}", cmd + [opt, bad], [opt])
            c.add(f"run {opt} {bad!r}", ["run", "--policy", "learned", "--traces", "0-0", "--days", "0-1", "--csv", out, opt, bad], [opt])
        for bad in ["nan", "inf", "-1"]:
            c.add(f"advise {opt} {bad!r}", ["advise", "--db", os.path.join(c.tmp, "no.db"), "--start", "08:00", opt, bad], [opt])
            c.add(f"fly {opt} {bad!r}", ["fly", "--connect", "tcp:127.0.0.1:9", "--events", "trace:0:0", opt, bad], [opt])
    for bad in ["25:00", "24:00", "08:60", "8", "08", "-1:00", "08:00:60", "08:-1", "nan", "",
                "99999999999:00", "4294967304:00", "08:00x", "8h", "08.00", ":", "08::00", "08:00:00:00"]:
        c.add(f"simulate --start {bad!r}", ["simulate", "--policy", "go", "--start", bad], ["--start"])
        c.add(f"advise --start {bad!r}", ["advise", "--db", os.path.join(c.tmp, "no.db"), "--start", bad], ["--start"])
    for opt, good in {"--policy": "learned", "--regressor": "tree", "--reset": "reset1", "--profile": "guided",
                      "--scenario": "out-in"}.items():
        for bad in variants(good)[:4] + ["", " ", good + " "]:
            c.add(f"simulate {opt} {bad!r}", ["simulate", "--policy", "learned", opt, bad] if opt != "--policy" else ["simulate", opt, bad], [opt])
    for bad in ["0", "-1", "x", "nan", "1.5", "4294967308", "99999999999999999999", "", "infinity", "INF "]:
        c.add(f"simulate --memory {bad!r}", ["simulate", "--policy", "learned", "--memory", bad], ["--memory"])
        c.add(f"run --memory {bad!r}", ["run", "--policy", "learned", "--traces", "0-0", "--csv", out, "--memory", bad], ["--memory"])
    perceptron = {"--neighbourhood": NOT_FINITE + ["-1", "x"], "--history": ["0", "-1", "1.5", "x", "nan"] + WRAPS[:3],
                  "--threshold": NOT_FINITE + ["-1"], "--learning-rate": NOT_FINITE + ["-0.1"]}
    for opt, bads in perceptron.items():
        for bad in bads:
            c.add(f"simulate {opt} {bad!r}", ["simulate", "--policy", "perceptron", opt, bad], [opt])
    for opt in ["--traces", "--days", "--jobs"]:
        for bad in ["0", "-1", "1.5", "x", "nan", "", "1e3"] + WRAPS[:4] + (["1"] if opt == "--days" else []):
            c.add(f"bench {opt} {bad!r}", ["bench", "--out", os.path.join(c.tmp, "b"), "--no-figures", opt, bad], [opt])
    for bad in ["stabel", "no-such.toml", "flip8", ""]:
        c.add(f"bench --worlds {bad!r}", ["bench", "--out", os.path.join(c.tmp, "b"), "--no-figures", "--traces", "1", "--days", "2", "--worlds", bad], [bad or "--worlds"])
    for bad in ["learnd", "oracle2", ""]:
        c.add(f"bench --policies {bad!r}", ["bench", "--out", os.path.join(c.tmp, "b"), "--no-figures", "--traces", "1", "--days", "2", "--policies", bad], ["--policies"] + ([bad] if bad else []))
    for bad in ["E6", "e1", "", "V3"]:
        c.add(f"reproduce --only {bad!r}", ["reproduce", "--out", os.path.join(c.tmp, "r"), "--only", bad], ["--only"])
    for bad in ["stabel", "no-such.toml", ""]:
        c.add(f"traces --world {bad!r}", ["traces", "--world", bad, "--seed", "1", "--out", os.path.join(c.tmp, "t.csv")], ["--world"] + ([bad] if bad else []))
    for bad in ["nan", "inf", "-1", "1e999"]:
        c.add(f"validate --proc-time {bad!r}", ["validate", "v1", "--proc-time", bad], ["--proc-time"])
    for bad in ["v3", "V1", ""]:
        c.add(f"validate {bad!r}", ["validate", bad], [bad] if bad else ["v1"])
    for opt in ["--link-timeout", "--connect-timeout", "--process-timeout"]:
        for bad in ["-0", "1e-400", "86401", "1e308", "x", "nan"]:
            c.add(f"fly {opt} {bad!r}", ["fly", "--connect", "tcp:127.0.0.1:9", "--events", "trace:0:0", opt, bad], [opt])
    for bad in ["tcp:", "tcp:127.0.0.1", "tcp:127.0.0.1:65536", "tcp:127.0.0.1:-1", "tcp:127.0.0.1:x",
                "udp:127.0.0.1:4294967297", "serial:/dev/ttyX", "serial:/dev/ttyX:x", "serial:/dev/ttyX:0",
                "http://x", ""]:
        c.add(f"fly --connect {bad!r}", ["fly", "--connect", bad, "--events", "trace:0:0", "--connect-timeout", "1"], ["--connect"])
        c.add(f"vehicle --listen {bad!r}", ["vehicle", "--listen", bad, "--duration", "1"], ["--listen"])
    for bad in ["0", "-2", "nan", "inf", "x", "2,,4", "4294967298"]:
        c.add(f"calibrate --proc-times {bad!r}", ["calibrate", "--connect", "tcp:127.0.0.1:9", "--proc-times", bad], ["--proc-times"])
    for bad in ["-35.36", "-35.36,149.16,5", "nan,nan", "-91,0", "0,-181", ""]:
        c.add(f"vehicle --home {bad!r}", ["vehicle", "--listen", "tcp:127.0.0.1:0", "--duration", "1", "--home", bad], ["--home"])
    for bad in ["trace:0", "trace:0:0:0", "trace::", "trace:1.5:0", "trace:0:nan", "trace:0:99999999999", "Trace:0:0"]:
        c.add(f"fly --events {bad!r}", ["fly", "--connect", "tcp:127.0.0.1:9", "--events", bad], ["--events"])
    for bad in ["1.5", "x", "-1", "18446744073709551616"]:
        c.add(f"traces --seed {bad!r}", ["traces", "--world", "stable", "--seed", bad, "--out", os.path.join(c.tmp, "t.csv")], ["--seed"])
    required = {"advise": ["--db", os.path.join(c.tmp, "no.db"), "--start", "08:00"],
                "traces": ["--world", "stable", "--seed", "1", "--out", os.path.join(c.tmp, "t.csv")],
                "estimate": ["--experience", os.path.join(c.tmp, "no.csv")]}
    for cmd in ["simulate", "run", "advise", "reproduce", "bench", "traces", "estimate", "timings"]:
        c.add(f"{cmd} unknown option", [cmd] + required.get(cmd, []) + ["--colour", "red"], ["--colour"])
    c.add("unknown command", ["simulat"], ["simulat"])


def main():
    staygo, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    tmp = tempfile.mkdtemp(prefix="staygo-heldout-")
    try:
        c = Cases(tmp)
        setup_cases(c, src)
        schedule_cases(c, src)
        world_cases(c)
        plan_cases(c)
        params_cases(c)
        table_cases(c)
        option_cases(c)
        if "--list" in sys.argv:
            for label, argv, _, _ in c.items:
                print(label, "::", " ".join(argv)[:200])
            print(len(c.items), "cases")
            return 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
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
