#!/usr/bin/env bash
# A sweep as a Slurm job array: one array task per shard, each taking its shard from
# SLURM_ARRAY_TASK_ID / _COUNT (staygo sweep --shard auto). Submit with as many tasks as shards:
#   sbatch --array=0-3 scripts/cluster/sweep.sbatch GRID.toml OUT_DIR
# then merge once every task has ended (or let Slurm do it):
#   sbatch --wait --array=0-3 scripts/cluster/sweep.sbatch GRID.toml OUT_DIR && staygo sweep merge OUT_DIR
#   sbatch --dependency=afterok:JOBID --wrap "staygo sweep merge OUT_DIR"
# A task that is killed or fails leaves its shard undone; resubmitting the array reruns only
# the shards not complete. STAYGO (exported by sbatch) names the staygo binary.
#SBATCH --job-name=staygo-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=staygo-sweep-%A_%a.out
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 GRID.toml OUT_DIR" >&2
  exit 2
fi
exec "${STAYGO:-staygo}" sweep "$1" --out "$2" --shard auto --jobs "${SLURM_CPUS_PER_TASK:-1}"
