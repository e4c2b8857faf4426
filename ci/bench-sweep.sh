#!/usr/bin/env bash
# Benchmark (not a test): `galio sweep`'s local executor (issue 18). 1) Throughput: RUNS runs of
# 60 s industrial cuts (4 values of the LiDAR's range noise x RUNS/4 seeds) through the sweep on
# JOBS jobs, in runs per hour, and the same runs called directly (`galio drive` with the same
# arguments, JOBS at a time through xargs): the sweep machinery's overhead. 2) Disk: the peak
# size of a 100-run sweep (10 s cuts) without --keep.
# Usage: ci/bench-sweep.sh [RUNS] [JOBS]     (default: 16 runs, 2 jobs)
# OUT: where the sweeps go (default: a temporary folder). GALIO: the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
galio="$(readlink -f "${GALIO:-./build/apps/galio}")"
runs="${1:-16}"
jobs="${2:-2}"
out="${OUT:-$(mktemp -d)}"
rm -rf "$out/throughput" "$out/direct" "$out/disk"
mkdir -p "$out/direct"
seeds=$((runs / 4))

cat >"$out/throughput.yaml" <<EOF
description: bench-sweep.sh throughput
scenes: [industrial]
seeds: $seeds
duration_s: 60
run: estimate_gps
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.015, 0.02, 0.03]}
metrics: [ape_se3_mean_m, p99_ms]
EOF
start=$(date +%s.%N)
"$galio" sweep "$out/throughput.yaml" --out "$out/throughput" --jobs "$jobs" >/dev/null 2>&1
sweep_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

# The same runs directly: the arguments the sweep gave each (sweep/sweep_runs.h), one per line.
for value in 0.01 0.015 0.02 0.03; do
  for seed in $(seq 1 "$seeds"); do
    echo "drive --scene industrial --duration 60 --seed $seed --no-map --quiet --threads 1" \
      "--overwrite --set closed_loop.pose=truth --set sim.lidar.range_noise_m=$value" \
      "--out $out/direct/$value-$seed"
  done
done >"$out/direct.txt"
start=$(date +%s.%N)
xargs -P "$jobs" -L 1 "$galio" <"$out/direct.txt" >/dev/null 2>&1
direct_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

cat >"$out/disk.yaml" <<EOF
description: bench-sweep.sh disk
scenes: [block]
seeds: 25
duration_s: 10
run: estimate_no_gps
axes:
  sim.lidar.range_noise_m: {values: [0.01, 0.015, 0.02, 0.03]}
EOF
peak=0
"$galio" sweep "$out/disk.yaml" --out "$out/disk" --jobs "$jobs" >/dev/null 2>&1 &
pid=$!
while kill -0 "$pid" 2>/dev/null; do
  if [ -d "$out/disk" ]; then
    size=$(du -sk "$out/disk" 2>/dev/null | cut -f1) || size=0
    [ "${size:-0}" -gt "$peak" ] && peak=$size
  fi
  sleep 0.2
done
wait "$pid"
final=$(du -sk "$out/disk" | cut -f1)

awk -v n="$runs" -v s="$sweep_s" -v d="$direct_s" -v j="$jobs" -v peak="$peak" -v final="$final" 'BEGIN {
  printf "throughput: %d runs of 60 s industrial cuts on %d jobs: sweep %.1f s (%.0f runs/hour), direct %.1f s (%.0f runs/hour): overhead %+.1f %%\n",
    n, j, s, 3600 * n / s, d, 3600 * n / d, 100 * (s - d) / d
  printf "disk: a 100-run sweep without --keep: peak %.1f MB while running, %.1f MB at the end\n", peak / 1024, final / 1024
  print "targets: overhead <= 3 %; disk under 50 MB"
}'
echo "sweeps: $out"
