#!/usr/bin/env bash
# Benchmark (not a test): the whole system, `galio run`, on whole simulated routes.
# Prints, per scene, the paper-style position error table (absolute in ENU and SE(3)-aligned,
# for ours, LiDAR-inertial only and the raw GPS fixes), GPS fixes fused and rejected, the real-
# time factor of the full system and of the whole `galio run`, and peak memory.
# Usage: ci/bench-gps.sh [SEED] [SCENES...]   (default: seed 21, industrial harbor)
set -euo pipefail
cd "$(dirname "$0")/.."
galio="${GALIO:-./build/apps/galio}"
seed="${1:-21}"
shift || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(industrial harbor)
work="${BENCH_DIR:-$(mktemp -d)}"
mkdir -p "$work"
for scene in "${scenes[@]}"; do
  data="$work/$scene-$seed"
  if [ ! -f "$data/meta.yaml" ]; then
    $galio simulate --scene "$scene" --seed "$seed" --out "$data" --overwrite >/dev/null 2>&1
  fi
  duration=$(awk '/^duration_s:/ {print $2}' "$data/meta.yaml")
  echo "== $scene (seed $seed, ${duration%.*} s)"
  /usr/bin/time -v "$galio" run --dataset "$data" --out "$work/run-$scene-$seed" --overwrite \
    2>"$work/time.txt" | sed -n '/^Position error/,$p' | sed 's/^/   /'
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,p,":"); s=0; for(i=1;i<=n;i++) s=s*60+p[i]; print s}' "$work/time.txt")
  echo "   whole galio run (dataset given): ${wall} s wall," \
       "$(awk -v d="$duration" -v w="$wall" 'BEGIN {printf "%.1fx real time", d / w}')"
done
