#!/usr/bin/env bash
# fly-sitl.sh: checks staygo's AUTO profile and `fly --mode auto` on a real ArduCopter SITL
# (issue 15, item 6; scripts/sitl/README.md). Not run in CI: it builds ArduPilot.
#
#   scripts/sitl/fly-sitl.sh [--ardupilot DIR] [--connect LINK] [--staygo BIN] [--out DIR]
#                            [--tolerance FRACTION]
#
# Without --connect it builds Copter SITL in DIR (cloned from GitHub at the commit our SITL
# tables were measured on when DIR does not exist), starts it with WPNAV_SPEED 400 (the paper's
# 4 m/s) and connects to tcp:127.0.0.1:5760. With --connect it flies an autopilot that is
# already running (a SITL you started, or `emulator`, staygo's own emulated ArduCopter).
# Then:
#   1. `staygo calibrate --mode auto`: the AUTO legs and penalties, beside `timings --profile auto`;
#   2. a paper mission in AUTO (trace 0, day 5) with wait, go and learned (a store warmed with
#      days 0-4), each against `simulate --profile auto` of the same trace and day: the same
#      decisions and a mission time within --tolerance (default 0.01, issue 15's 1 %).
# Writes DIR/calibration-auto.csv, DIR/timings-auto.json, DIR/<policy>-fly.json and -sim.json,
# and DIR/summary.csv (policy,sim_s,fly_s,rel_diff,decisions_equal,ok). Exit 0 when every
# mission is within the tolerance, 1 when one is not or a step fails, 2 on a bad option.
set -euo pipefail

ardupilot=""
connect=""
staygo=${STAYGO:-staygo}
out=sitl-check
tolerance=0.01
# ArduPilot master as our SITL tables were measured (config/calibration/README.md).
ardupilot_commit=90700977

usage() { sed -n '4,6p' "$0" | sed 's/^# \{0,3\}//' >&2; }
die2() { echo "fly-sitl.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --ardupilot) ardupilot=${2:?}; shift 2 ;;
    --connect) connect=${2:?}; shift 2 ;;
    --staygo) staygo=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --tolerance) tolerance=${2:?}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage; die2 "unknown option $1" ;;
  esac
done
python3 -c "import sys; t = float(sys.argv[1]); assert 0 <= t < 1" "$tolerance" 2>/dev/null ||
  die2 "--tolerance $tolerance is not a fraction in [0, 1)"
command -v "$staygo" >/dev/null || die2 "--staygo $staygo: not found"
[ -n "$connect" ] || [ -n "$ardupilot" ] || die2 "give --ardupilot DIR (to build SITL) or --connect LINK"
mkdir -p "$out"

sitl_pid=""
cleanup() { if [ -n "$sitl_pid" ] && kill -0 "$sitl_pid" 2>/dev/null; then kill "$sitl_pid"; fi; }
trap cleanup EXIT

if [ -z "$connect" ]; then
  if [ ! -d "$ardupilot" ]; then
    git clone https://github.com/ArduPilot/ardupilot.git "$ardupilot"
    git -C "$ardupilot" checkout "$ardupilot_commit"
    git -C "$ardupilot" submodule update --init --recursive
  fi
  (cd "$ardupilot" && ./waf configure --board sitl && ./waf copter)
  # The paper's speed over copter.parm (every other parameter ArduCopter's default).
  printf 'WPNAV_SPEED 400\n' >"$out/staygo.parm"
  parm=$(realpath "$out/staygo.parm")
  (cd "$ardupilot" && exec build/sitl/bin/arducopter --model quad --speedup 10 \
    --defaults "Tools/autotest/default_params/copter.parm,$parm" -I0) >"$out/sitl.log" 2>&1 &
  sitl_pid=$!
  connect=tcp:127.0.0.1:5760
fi

echo "fly-sitl.sh: calibrate --mode auto on $connect" >&2
"$staygo" calibrate --connect "$connect" --mode auto --connect-timeout 120 \
  --out "$out/calibration-auto.csv"
"$staygo" timings --profile auto --json >"$out/timings-auto.json"

trace=0
day=5
db="$out/learned.db"
rm -f "$db"
"$staygo" run --policy learned --profile auto --db "$db" --traces $trace-$trace \
  --days 0-$((day - 1)) --csv "$out/warm.csv"
for policy in wait go learned; do
  echo "fly-sitl.sh: $policy, trace $trace day $day, fly --mode auto against simulate" >&2
  "$staygo" simulate --profile auto --policy $policy --trace $trace --day $day --json \
    >"$out/$policy-sim.json"
  if [ $policy = learned ]; then with=(--db "$db"); else with=(--policy $policy); fi
  "$staygo" fly --connect "$connect" --mode auto --plan paper "${with[@]}" \
    --events trace:$trace:$day --connect-timeout 120 --json >"$out/$policy-fly.json"
done

python3 - "$out" "$tolerance" <<'EOF'
import json, sys
out, tolerance = sys.argv[1], float(sys.argv[2])
rows, ok_all = [], True
for policy in ("wait", "go", "learned"):
    sim = json.load(open(f"{out}/{policy}-sim.json"))
    fly = json.load(open(f"{out}/{policy}-fly.json"))
    same = [(a["decision"], a["event"]) for a in sim["decisions"]] == \
           [(b["decision"], b["event"]) for b in fly["decisions"]]
    ts, tf = sim["mission_time_s"], fly["mission_time_s"]
    rel = (tf - ts) / ts
    ok = same and abs(rel) <= tolerance
    ok_all &= ok
    rows.append(f"{policy},{ts:.3f},{tf:.3f},{rel:.6f},{int(same)},{int(ok)}")
with open(f"{out}/summary.csv", "w") as f:
    f.write("policy,sim_s,fly_s,rel_diff,decisions_equal,ok\n" + "\n".join(rows) + "\n")
print("policy,sim_s,fly_s,rel_diff,decisions_equal,ok", *rows, sep="\n")
sys.exit(0 if ok_all else 1)
EOF
