#!/usr/bin/env bash
# scripts/sitl/fly-sitl.sh against staygo's emulated ArduCopter (simulated time, no SITL): the
# script's steps and its verdict. It passes where fly equals simulate (the emulator: within
# 0.005 %), fails (exit 1) where the tolerance is below that difference, and refuses a bad
# option (exit 2). Usage: sitl_script_test.sh STAYGO_BINARY
set -euo pipefail
staygo=${1:?usage: sitl_script_test.sh STAYGO_BINARY}
script="$(dirname "$0")/../../scripts/sitl/fly-sitl.sh"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "sitl_script_test: $*" >&2; exit 1; }

bash "$script" --connect emulator --staygo "$staygo" --out "$dir/ok" >"$dir/ok.out" 2>"$dir/ok.err" ||
  fail "against the emulator: exit $? ($(tail -1 "$dir/ok.err"))"
[ "$(head -1 "$dir/ok/summary.csv")" = "policy,sim_s,fly_s,rel_diff,decisions_equal,ok" ] ||
  fail "summary.csv header: $(head -1 "$dir/ok/summary.csv")"
[ "$(tail -n +2 "$dir/ok/summary.csv" | cut -d, -f1 | tr '\n' ' ')" = "wait go learned " ] ||
  fail "summary.csv policies: $(cat "$dir/ok/summary.csv")"
[ "$(tail -n +2 "$dir/ok/summary.csv" | cut -d, -f5,6 | sort -u)" = "1,1" ] ||
  fail "a mission is not ok: $(cat "$dir/ok/summary.csv")"
grep -q '^penalty,50,12,' "$dir/ok/calibration-auto.csv" || fail "no AUTO penalty row for procT 12"

status=0
bash "$script" --connect emulator --staygo "$staygo" --out "$dir/tight" --tolerance 0.0000001 \
  >/dev/null 2>&1 || status=$?
[ "$status" = 1 ] || fail "a tolerance below the emulator's difference: exit $status, not 1"
grep -q ',1,0$' "$dir/tight/summary.csv" || fail "no mission marked not ok: $(cat "$dir/tight/summary.csv")"

status=0
bash "$script" --connect emulator --staygo "$staygo" --tolerance 2 2>"$dir/bad.err" || status=$?
[ "$status" = 2 ] || fail "--tolerance 2: exit $status, not 2"
[ "$(wc -l <"$dir/bad.err")" = 1 ] || fail "--tolerance 2: not one line: $(cat "$dir/bad.err")"
echo "sitl_script_test: ok"
