#!/usr/bin/env bash
# A sweep's N shards run by GNU parallel (Debian's `parallel`), one process per shard, then
# merged. On several machines, add parallel's --sshlogin (the folder must be shared).
# usage: scripts/cluster/sweep-parallel.sh GRID.toml OUT_DIR N   (STAYGO=path/to/staygo)
# The one command line it runs, for N = 3:
#   parallel --will-cite -j 3 staygo sweep GRID.toml --out DIR --shard {}/3 --jobs 1 ::: 0 1 2 \
#     && staygo sweep merge DIR
set -euo pipefail
if [ $# -ne 3 ]; then
  echo "usage: $0 GRID.toml OUT_DIR SHARDS" >&2
  exit 2
fi
grid=$1 out=$2 shards=$3
staygo=${STAYGO:-staygo}
parallel --will-cite --halt now,fail=1 -j "$shards" \
  "$staygo" sweep "$grid" --out "$out" --shard "{}/$shards" --jobs 1 ::: $(seq 0 $((shards - 1)))
"$staygo" sweep merge "$out"
