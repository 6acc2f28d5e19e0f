#!/usr/bin/env bash
# GNU parallel (Debian's parallel) runs a grid's 3 shards through scripts/cluster/
# sweep-parallel.sh and merges: the files equal an unsharded run's, byte for byte.
# usage: tests/sweep/parallel_test.sh path/to/staygo SOURCE_DIR
set -euo pipefail
staygo=$(realpath "$1")
source_dir=$2
command -v parallel >/dev/null || { echo "FAIL: GNU parallel not found (scripts/install-deps.sh)" >&2; exit 1; }
work=$(mktemp -d /tmp/staygo-parallel.XXXXXX)
trap 'rm -rf "$work"' EXIT
cat >"$work/grid.toml" <<'GRID'
[sweep]
traces = 2
days = 10
metrics = ["mean_ri", "median_ri", "p95_ri", "worst_ri", "gain", "resets"]
baseline = "go"
zip = [["sense_time_s", "proc_time_s"]]
[axes]
sense_time_s = [0.5, 1, 2]
proc_time_s = [5, 10, 20]
memory = [4, "inf"]
scenario = ["out", "in-out"]
GRID
"$staygo" sweep "$work/grid.toml" --out "$work/whole" --jobs 2 --quiet
STAYGO="$staygo" "$source_dir/scripts/cluster/sweep-parallel.sh" "$work/grid.toml" "$work/split" 3 >/dev/null
for i in 0 1 2; do
  [ -f "$work/split/shards/shard-$i-of-3.tsv" ] || { echo "FAIL: shard $i/3 missing" >&2; exit 1; }
done
for f in sweep.csv sweep.json; do
  cmp "$work/whole/$f" "$work/split/$f" || { echo "FAIL: $f differs" >&2; exit 1; }
done
rows=$(($(wc -l <"$work/whole/sweep.csv") - 1))
[ "$rows" -eq 12 ] || { echo "FAIL: $rows cells, want 3 x 2 x 2 = 12" >&2; exit 1; }
echo "ok: GNU parallel, 3 shards merged = unsharded ($rows cells)"
