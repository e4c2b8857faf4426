#!/usr/bin/env bash
# Benchmark (not a test): LiDAR-inertial odometry drift over many seeds of one scene, since one
# seed says little where the result swings from seed to seed (the harbor's dark road).
# Prints per seed the RPE over 100 m (translation %) of trajectory.tum (the final one, LiDAR
# outages re-solved) and of trajectory_online.tum (as estimated at each revolution), then for
# each the median, the mean, the worst seed, how many seeds are within LIMIT % and how many
# diverged (> 5 %). With WITH_GPS=1 it also runs the GPS-aided estimate and prints its
# SE(3)-aligned mean and max position error per seed and the worst seed's.
# Usage: ci/bench-odometry-seeds.sh [SCENE] [FIRST_SEED] [COUNT] [LIMIT]
#        (default: harbor, seeds 31..50, 1.0 %); BENCH_DIR keeps the datasets between runs,
#        KEEP_DATA=0 deletes each dataset once its seed is measured (a harbor drive is 0.8 GB).
set -euo pipefail
cd "$(dirname "$0")/.."
galio="${GALIO:-./build/apps/galio}"
scene="${1:-harbor}"
first="${2:-31}"
count="${3:-20}"
limit="${4:-1.0}"
work="${BENCH_DIR:-$(mktemp -d)}"
mkdir -p "$work"

with_gps="${WITH_GPS:-0}"
keep_data="${KEEP_DATA:-1}"

one() {  # seed -> "seed rpe_final rpe_online [se3_mean se3_max]"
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
  local line
  line="$seed $(rpe trajectory.tum) $(rpe trajectory_online.tum)"
  if [ "$with_gps" = 1 ]; then
    $galio estimate "$data" --out "$run-gps" --overwrite --no-map >"$work/log-$seed" 2>&1 ||
      { cat "$work/log-$seed" >&2; return 1; }
    line="$line $($galio evaluate --truth "$data/ground_truth.tum" --estimate "$run-gps/trajectory.tum" \
      --align se3 | awk '/^position \[m\]/ {print $5, $3}')"
  fi
  [ "$keep_data" = 1 ] || rm -rf "$data"
  echo "$line"
}

echo "== $scene, seeds $first..$((first + count - 1)): LiDAR-inertial RPE over 100 m [%]"
if [ "$with_gps" = 1 ]; then
  echo "  seed    final   online   (GPS-aided SE(3) error [m]: mean, max)"
else
  echo "  seed    final   online"
fi
# Two seeds at a time, one per core.
for ((seed = first; seed < first + count; seed += 2)); do
  one "$seed" >"$work/rpe-$seed" &
  if ((seed + 1 < first + count)); then one $((seed + 1)) >"$work/rpe-$((seed + 1))" & fi
  wait
done
for ((seed = first; seed < first + count; ++seed)); do cat "$work/rpe-$seed"; done |
  tee "$work/rpe-all" |
  awk '{printf "%6d %8.3f %8.3f", $1, $2, $3; if (NF >= 5) printf "   %8.3f %8.3f", $4, $5; print ""}'
for column in 2 3; do
  name=$([ $column = 2 ] && echo "final (trajectory.tum)" || echo "online (trajectory_online.tum)")
  sort -g -k$column "$work/rpe-all" | awk -v c="$column" -v limit="$limit" -v name="$name" '
    {v[NR] = $c; seed[NR] = $1; s += $c; if ($c <= limit) n++; if ($c > 5) d++}
    END {m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
         printf "%s over %d seeds: median %.3f %%, mean %.3f %%, worst %.3f %% (seed %d); within %.1f %%: %d; diverged (> 5 %%): %d\n",
                name, NR, m, s / NR, v[NR], seed[NR], limit, n + 0, d + 0}'
done
if [ "$with_gps" = 1 ]; then
  sort -g -k5 "$work/rpe-all" | awk -v limit=1.5 '
    {v[NR] = $5; seed[NR] = $1; s += $4; if ($5 <= limit) n++}
    END {printf "GPS-aided SE(3) over %d seeds: mean of means %.3f m; max worst %.3f m (seed %d); max within %.1f m: %d\n",
                NR, s / NR, v[NR], seed[NR], limit, n + 0}'
fi
