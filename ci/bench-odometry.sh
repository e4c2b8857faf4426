#!/usr/bin/env bash
# Benchmark (not a test): LiDAR-inertial odometry on whole simulated routes.
# Prints, per scene: RPE over 100 m (translation %, rotation deg/100 m), SE(3)-aligned ATE mean
# and max, per-revolution processing time (median, p99), whole-run real-time factor and peak
# memory, for LiDAR-inertial and for LiDAR-only (the same code with the IMU off); for
# LiDAR-inertial also the trajectory as estimated at each revolution, before the LiDAR outages
# are re-solved (estimator/window/outage_smoother.h).
# Usage: ci/bench-odometry.sh [SEED] [SCENES...]   (default: seed 21, industrial harbor)
set -euo pipefail
cd "$(dirname "$0")/.."
galio="${GALIO:-./build/apps/galio}"
seed="${1:-21}"
shift || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(industrial harbor)
work="${BENCH_DIR:-$(mktemp -d)}"
mkdir -p "$work"

stats() {  # median and p99 of the milliseconds column of timing.csv
  tail -n +2 "$1" | cut -d, -f2 | sort -g | awk '{a[NR]=$1} END {
    m=a[int((NR+1)/2)]; p=a[int(NR*0.99+0.999)]; printf "median %.2f ms, p99 %.2f ms", m, p}'
}

for scene in "${scenes[@]}"; do
  data="$work/$scene-$seed"
  if [ ! -f "$data/meta.yaml" ]; then
    $galio simulate --scene "$scene" --seed "$seed" --no-render --out "$data" --overwrite >/dev/null 2>&1
  fi
  duration=$(awk '/^duration_s:/ {print $2}' "$data/meta.yaml")
  for mode in lidar-inertial lidar-only; do
    flags=(--no-gps --no-map)
    [ "$mode" = lidar-only ] && flags+=(--no-imu)
    run="$work/$scene-$seed-$mode"
    /usr/bin/time -v "$galio" estimate "$data" --out "$run" --overwrite "${flags[@]}" \
      >/dev/null 2>"$work/time.txt"
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,p,":"); s=0; for(i=1;i<=n;i++) s=s*60+p[i]; print s}' "$work/time.txt")
    rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2/1024}' "$work/time.txt")
    echo "== $scene (seed $seed, ${duration%.*} s), $mode"
    $galio evaluate --truth "$data/ground_truth.tum" --estimate "$run/trajectory.tum" \
      --align se3 --segment 100 | grep -E "position|rotation \[|L = " | sed 's/^/   /'
    if [ "$mode" = lidar-inertial ]; then
      echo "   as estimated at each revolution (trajectory_online.tum, no outage re-solved):"
      $galio evaluate --truth "$data/ground_truth.tum" --estimate "$run/trajectory_online.tum" \
        --align se3 --segment 100 | grep -E "position|L = 100" | sed 's/^/     /'
    fi
    echo "   per revolution: $(stats "$run/timing.csv"); whole run ${wall} s wall," \
         "$(awk -v d="$duration" -v w="$wall" 'BEGIN {printf "%.1fx real time", d / w}'); peak memory ${rss} MiB"
  done
done
