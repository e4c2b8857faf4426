#!/usr/bin/env bash
# Benchmark (not a test): how far the simulated low-cost receiver's fixes are from the truth,
# seed after seed, and so the floor of any absolute (ENU) position taken from them.
# The receiver's error wanders over minutes (sensor_models/gnss/gps_receiver_model.h), so over
# a drive of a few minutes most of it is one common offset that neither LiDAR nor IMU can see.
# Prints per seed the fixes' CEP, 95 % and max horizontal error and their common offset, then
# the offset's distribution and how many seeds have it within LIMIT metres.
# Usage: ci/bench-gps-floor.sh [SCENE] [FIRST_SEED] [COUNT] [LIMIT]
#        (default: industrial, seeds 101..125, 1.0 m)
set -euo pipefail
cd "$(dirname "$0")/.."
galio="${GALIO:-./build/apps/galio}"
scene="${1:-industrial}"
first="${2:-101}"
count="${3:-25}"
limit="${4:-1.0}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== $scene, seeds $first..$((first + count - 1)): GNSS fixes against the true antenna [m]"
printf "%6s %7s %7s %7s %8s %8s %8s\n" seed CEP 95% max east north offset
for ((seed = first; seed < first + count; ++seed)); do
  # The dataset is only needed for its meta.yaml; one thread leaves the other core to a
  # second copy of this script.
  if ! $galio simulate --scene "$scene" --seed "$seed" --no-render --threads 1 \
    --out "$work/d" --overwrite >"$work/log" 2>&1; then
    cat "$work/log" >&2
    exit 1
  fi
  awk -v seed="$seed" '
    /^gnss_error_m:/ {in_block = 1; next}
    in_block && /^  [a-z0-9_]+:/ {sub(":", "", $1); v[$1] = $2; next}
    in_block {in_block = 0}
    END {printf "%6d %7.2f %7.2f %7.2f %8.2f %8.2f %8.2f\n", seed, v["cep"], v["p95"], v["max"],
         v["offset_east"], v["offset_north"], v["offset"]}' "$work/d/meta.yaml"
done | tee "$work/rows.txt"
sort -g -k7 "$work/rows.txt" | awk -v limit="$limit" '
  {o[NR] = $7; s += $7; if ($7 <= limit) n++}
  END {printf "common offset over %d seeds: median %.2f m, mean %.2f m, min %.2f m, max %.2f m; " \
       "within %.1f m: %d of %d\n", NR, o[int((NR + 1) / 2)], s / NR, o[1], o[NR], limit, n, NR}'
