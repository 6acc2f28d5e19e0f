#!/usr/bin/env bash
# The outputs staygo computes, held to their SHA-256 digests (tests/scripts/output_digests.txt):
# reproduce's CSVs, the default benchmark's bench.csv and bench.json, each examples/sweeps grid's
# sweep.csv and sweep.json, `simulate --json` for every policy and scenario (both profiles),
# `timings --json` and two campaigns. A refactoring must leave every one byte-identical; a change
# of results on purpose updates the list in the same commit (`output_digests.sh STAYGO --update`)
# and says which outputs changed and why.
# Usage: output_digests.sh STAYGO_BINARY [--update]
set -euo pipefail
staygo=$(realpath "$1")
mode=${2:-check}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
list=$here/output_digests.txt
out=$(mktemp -d /tmp/staygo-digests.XXXXXX)
trap 'rm -rf "$out"' EXIT
# A failing command's messages, which the runs below keep in $out/log, are shown before exit.
trap 'echo "output_digests: a command failed; its messages:" >&2; cat "$out/log" >&2' ERR
cd "$repo"

"$staygo" reproduce --out "$out/reproduce" --no-figures --quiet >/dev/null
"$staygo" bench --out "$out/bench" --no-figures >/dev/null 2>>"$out/log"
for grid in examples/sweeps/*.toml; do
  "$staygo" sweep "$grid" --out "$out/sweep-$(basename "$grid" .toml)" --no-figures >/dev/null 2>>"$out/log"
done
mkdir -p "$out/simulate"
for policy in wait go random oracle oracle-yesterday learned perceptron adaptive; do
  for scenario in out out-in in-out; do
    "$staygo" simulate --policy "$policy" --scenario "$scenario" --day 12 --json \
      >"$out/simulate/$policy-$scenario.json"
  done
  "$staygo" simulate --policy "$policy" --profile auto --day 5 --json >"$out/simulate/$policy-auto.json"
done
"$staygo" timings --json >"$out/timings.json"
"$staygo" timings --profile auto --json >"$out/timings-auto.json"
"$staygo" run --policy adaptive --world flip7 --scenario out --traces 0-2 --days 0-60 \
  --csv "$out/run-adaptive-flip7.csv" >/dev/null
"$staygo" run --policy learned --world changing --scenario in-out --traces 0-1 --days 0-40 \
  --csv "$out/run-learned-changing.csv" >/dev/null

# Every output but the ones holding wall times (reproduce's summary.json) and the sweep's
# bookkeeping (shards, manifests, the grid's copy).
(cd "$out" && find . -type f \( -name '*.csv' -o -name '*.json' \) ! -name summary.json \
   ! -path '*/shards/*' ! -name 'manifest*' | LC_ALL=C sort | xargs sha256sum) >"$out/digests.txt"

if [ "$mode" = --update ]; then
  { echo "# SHA-256 of staygo's outputs (tests/scripts/output_digests.sh writes and checks this list)"
    cat "$out/digests.txt"; } >"$list"
  echo "output_digests: wrote $(wc -l <"$out/digests.txt") digests to $list"
  exit 0
fi
if diff <(grep -v '^#' "$list") "$out/digests.txt" >"$out/diff.txt"; then
  echo "output_digests: all $(wc -l <"$out/digests.txt") outputs have their recorded digests"
else
  echo "output_digests: outputs differ from tests/scripts/output_digests.txt (< recorded, > now):" >&2
  cat "$out/diff.txt" >&2
  exit 1
fi
