#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for real: munged, slurmctld and slurmd on
# localhost with a minimal slurm.conf in a private folder (ports of its own, state of its own,
# nothing of the system's configuration touched). It submits a 4-shard sweep as a job array with
# `sbatch --wait` (scripts/cluster/sweep.sbatch), merges, compares the merged files with an
# unsharded run of the same grid, and stops every daemon it started, on failure too (trap).
# Needs root (munged and slurmd run as root here); exits 77 (skipped) only when not root.
# usage: scripts/cluster/test-slurm-local.sh path/to/staygo
set -euo pipefail
if [ $# -ne 1 ]; then
  echo "usage: $0 path/to/staygo" >&2
  exit 2
fi
staygo=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: a local Slurm cluster needs root"
  exit 77
fi
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (scripts/install-deps.sh)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/staygo-slurm.XXXXXX)
chmod 700 "$work"
pids=()
cleanup() {
  local status=$?
  # Jobs first (their slurmstepd outlive slurmd), then the daemons, newest first.
  if [ -n "${SLURM_CONF:-}" ] && [ "${#pids[@]}" -ge 3 ]; then
    timeout 5 scancel --partition=staygo 2>/dev/null || true
    for _ in $(seq 1 50); do
      [ -z "$(timeout 5 squeue -h -p staygo 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[$i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  if [ "$status" -ne 0 ]; then
    for log in "$work"/*.log "$work"/out/*.out; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# Two free TCP ports for slurmctld and slurmd, not the defaults a real cluster may use.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

# munge: a key of its own, its socket in the private folder.
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge.key"
munged --foreground --force --key-file="$work/munge.key" --socket="$work/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munged.seed" \
  >"$work/munged.stdout.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 100); do [ -S "$work/munge.socket" ] && break; sleep 0.1; done
[ -S "$work/munge.socket" ] || { echo "FAIL: munged did not start" >&2; exit 1; }

node=$(hostname -s)
mkdir -p "$work/state" "$work/spool" "$work/out"
cat >"$work/slurm.conf" <<EOF
ClusterName=staygo-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=staygo Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.stdout.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.stdout.log" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 1 150); do
  state=$(timeout 5 sinfo -h -N -o %T 2>/dev/null | head -n 1 || true)
  [ "$state" = "idle" ] && break
  sleep 0.2
done
[ "$state" = "idle" ] || { echo "FAIL: the node is '$state', not idle" >&2; exit 1; }

# The grid: 24 cells, 2 traces x 10 days each.
cat >"$work/grid.toml" <<'EOF'
[sweep]
traces = 2
days = 10
metrics = ["mean_ri", "median_ri", "worst_ri", "gain", "resets"]
baseline = "wait"
heatmaps = [["proc_time_s", "WPNAV_SPEED"]]
[axes]
proc_time_s = [6, 10, 14]
WPNAV_SPEED = [300, 500]
policy = ["learned", "go", "perceptron", "adaptive"]
EOF
"$staygo" sweep "$work/grid.toml" --out "$work/whole" --jobs 2 --quiet
# Bounded here, below ctest's timeout, so that a hung job still ends in the trap's cleanup.
STAYGO="$staygo" timeout 50 sbatch --wait --array=0-3 --chdir="$work/out" --output="$work/out/%A_%a.out" \
  "$here/sweep.sbatch" "$work/grid.toml" "$work/sharded" >"$work/sbatch.log"

for i in 0 1 2 3; do
  [ -f "$work/sharded/shards/shard-$i-of-4.tsv" ] || { echo "FAIL: shard $i/4 missing" >&2; exit 1; }
done
"$staygo" sweep merge "$work/sharded" --quiet
for f in sweep.csv sweep.json; do
  cmp "$work/whole/$f" "$work/sharded/$f" || { echo "FAIL: $f differs from the unsharded run" >&2; exit 1; }
done
echo "ok: 4 Slurm array tasks merged = unsharded ($(wc -l <"$work/whole/sweep.csv") lines)"
