#!/usr/bin/env bash
# Benchmark (not a test): LiDAR-inertial odometry drift over many seeds of one scene, since one
# seed says little where the result swings from seed to seed (the harbor's dark road).
# Prints per seed the RPE over 100 m (translation %) of trajectory.tum (the final one, LiDAR
# outages re-solved) and of trajectory_online.tum (as estimated at each revolution), then for
# each the median, the mean, how many seeds are within LIMIT % and how many diverged (> 20 %).
# Usage: ci/bench-odometry-seeds.sh [SCENE] [FIRST_SEED] [COUNT] [LIMIT]
#        (default: harbor, seeds 31..50, 1.0 %); BENCH_DIR keeps the datasets between runs.
set -euo pipefail
cd "$(dirname "$0")/.."
galio="${GALIO:-./build/apps/galio}"
scene="${1:-harbor}"
first="${2:-31}"
count="${3:-20}"
limit="${4:-1.0}"
work="${BENCH_DIR:-$(mktemp -d)}"
mkdir -p "$work"

one() {  # seed -> "seed rpe_final rpe_online"
  local seed=$1 data="$work/$scene-$1" run="$work/odometry-$scene-$1"
  if [ ! -f "$data/meta.yaml" ]; then
    $galio simulate --scene "$scene" --seed "$seed" --no-render --threads 1 --out "$data" \
      --overwrite >"$work/log-$seed" 2>&1 || { cat "$work/log-$seed" >&2; return 1; }
  fi
  $galio estimate "$data" --out "$run" --overwrite --no-gps --no-map >"$work/log-$seed" 2>&1 ||
    { cat "$work/log-$seed" >&2; return 1; }
  rpe() {
    $galio evaluate --truth "$data/ground_truth.tum" --estimate "$run/$1" --align se3 \
      --segment 100 | awk '/^L = 100 m/ {print $6}'
  }
  echo "$seed $(rpe trajectory.tum) $(rpe trajectory_online.tum)"
}

echo "== $scene, seeds $first..$((first + count - 1)): LiDAR-inertial RPE over 100 m [%]"
echo "  seed    final   online"
# Two seeds at a time, one per core.
for ((seed = first; seed < first + count; seed += 2)); do
  one "$seed" >"$work/rpe-$seed" &
  if ((seed + 1 < first + count)); then one $((seed + 1)) >"$work/rpe-$((seed + 1))" & fi
  wait
done
for ((seed = first; seed < first + count; ++seed)); do cat "$work/rpe-$seed"; done |
  tee "$work/rpe-all" | awk '{printf "%6d %8.3f %8.3f\n", $1, $2, $3}'
for column in 2 3; do
  name=$([ $column = 2 ] && echo "final (trajectory.tum)" || echo "online (trajectory_online.tum)")
  sort -g -k$column "$work/rpe-all" | awk -v c="$column" -v limit="$limit" -v name="$name" '
    {v[NR] = $c; s += $c; if ($c <= limit) n++; if ($c > 20) d++}
    END {m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
         printf "%s over %d seeds: median %.3f %%, mean %.3f %%; within %.1f %%: %d; diverged (> 20 %%): %d\n",
                name, NR, m, s / NR, limit, n + 0, d + 0}'
done
