#!/usr/bin/env bash
# Benchmark (not a test): Slurm's share of `galio sweep --executor slurm` (issue 18), on a
# single-node cluster this script starts itself as root (munged, slurmctld, slurmd in a
# temporary folder on loopback ports of their own, as tests/slurm_cluster.h does) and stops at
# the end: the time from sbatch to the first task running, and the per-task overhead of a job
# array of empty tasks at a throttle; then a small sweep through both executors.
# Usage: ci/bench-slurm.sh [TASKS] [THROTTLE]     (default: 20 tasks, throttle 2)
set -euo pipefail
cd "$(dirname "$0")/.."
galio="$(readlink -f "${GALIO:-./build/apps/galio}")"
tasks="${1:-20}"
throttle="${2:-2}"
[ "$(id -u)" -eq 0 ] || { echo "bench-slurm: needs root (slurmd, munged)" >&2; exit 2; }
dir="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$dir"
}
trap cleanup EXIT
mkdir -p "$dir"/{munge,ctld,d,log}
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 600 "$dir/munge/munge.key"
/usr/sbin/munged --foreground --force --key-file="$dir/munge/munge.key" \
  --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed" &
pids+=($!)
host="$(hostname -s)"
port=$((20000 + $$ % 20000))
cat >"$dir/slurm.conf" <<EOF
ClusterName=galiobench
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/d
SlurmctldPidFile=$dir/ctld/slurmctld.pid
SlurmdPidFile=$dir/d/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=8000 State=UNKNOWN
PartitionName=bench Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
for _ in $(seq 100); do [ -S "$dir/munge/munge.socket" ] && break; sleep 0.1; done
/usr/sbin/slurmctld -D -i -f "$SLURM_CONF" >"$dir/log/ctld.out" 2>&1 &
pids+=($!)
/usr/sbin/slurmd -D -f "$SLURM_CONF" >"$dir/log/d.out" 2>&1 &
pids+=($!)
for _ in $(seq 300); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.1; done

now() { date +%s.%N; }
cat >"$dir/task.sh" <<EOF
#!/bin/bash
date +%s.%N > "$dir/started-\$SLURM_ARRAY_TASK_ID"
EOF
chmod +x "$dir/task.sh"
t0=$(now)
sbatch --parsable --array=0-0 --output=/dev/null "$dir/task.sh" >/dev/null
while [ ! -f "$dir/started-0" ]; do sleep 0.02; done
first=$(awk -v a="$t0" -v b="$(cat "$dir/started-0")" 'BEGIN { printf "%.2f", b - a }')
rm -f "$dir"/started-*
t0=$(now)
job=$(sbatch --parsable --array=0-$((tasks - 1))%"$throttle" --output=/dev/null "$dir/task.sh")
while squeue -h -j "$job" 2>/dev/null | grep -q .; do sleep 0.05; done
array=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')

cat >"$dir/sweep.yaml" <<EOF
description: bench-slurm.sh
scenes: [block]
seeds: [1, 2]
duration_s: 6
run: estimate_no_gps
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.03]}
metrics: [ape_se3_mean_m]
EOF
t0=$(now)
"$galio" sweep "$dir/sweep.yaml" --out "$dir/local" --jobs "$throttle" >/dev/null 2>&1
local_s=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')
t0=$(now)
"$galio" sweep "$dir/sweep.yaml" --out "$dir/slurm" --executor slurm --jobs "$throttle" >/dev/null 2>&1
slurm_s=$(awk -v a="$t0" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }')

awk -v f="$first" -v n="$tasks" -v t="$throttle" -v a="$array" -v l="$local_s" -v s="$slurm_s" 'BEGIN {
  printf "slurm: sbatch to the first task running %.2f s\n", f
  printf "slurm: %d empty tasks at throttle %d in %.1f s: %.2f s per task and slot\n", n, t, a, a * t / n
  printf "sweep of 4 short runs on %d jobs: local %.1f s, slurm %.1f s\n", t, l, s
}'
