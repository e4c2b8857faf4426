#!/usr/bin/env bash
# Benchmark (not a test): the closed loop's targets (issue 17). The whole industrial and harbor
# routes with the car steering on galio's estimate, and the same with it steering on the truth
# (the reference: what the path follower itself costs); then four faults on the whole industrial
# route (GPS jump of 80 m for 10 s, GPS outage of 60 s, LiDAR blackout of 2 s, 10 % LiDAR
# packet loss), from 80 s on. Seeds other than the test scenarios' (3-13). Per row: how many
# drives completed, collided and safe-stopped; the true cross-track error (mean, max), the
# localisation error the controller got (max), the closest approach to an obstacle, and the
# real-time factor, as the median over the seeds and the WORST seed (the largest value, and
# which seed). Every drive's run folder stays under OUT (report.md, drive.json, figures).
# Usage: ci/bench-closed-loop.sh [FIRST_SEED] [COUNT]     (default: seeds 101..105)
# OUT: where the runs go (default: a temporary folder); a run already there is not redone.
# GALIO: the binary (default build/apps/galio).
set -euo pipefail
cd "$(dirname "$0")/.."
galio="$(readlink -f "${GALIO:-./build/apps/galio}")"
first="${1:-101}"
count="${2:-5}"
out="${OUT:-$(mktemp -d)}"
mkdir -p "$out/scenarios"

# name|scene|extra YAML (faults)|--set arguments
ROWS=(
  "industrial|industrial||"
  "industrial-truth|industrial||--set closed_loop.pose=truth"
  "harbor|harbor||"
  "harbor-truth|harbor||--set closed_loop.pose=truth"
  "gps-jump-80m-10s|industrial|  - {type: gps_jump, t0_s: 80, duration_s: 10, jump_m: 80, bearing_deg: 45}|"
  "gps-outage-60s|industrial|  - {type: gps_outage, t0_s: 80, duration_s: 60}|"
  "lidar-blackout-2s|industrial|  - {type: lidar_blackout, t0_s: 80, duration_s: 2}|"
  "packet-loss-10pct|industrial|  - {type: lidar_packet_loss, t0_s: 5, duration_s: 400, probability: 0.1}|"
)

for row in "${ROWS[@]}"; do
  IFS='|' read -r name scene fault sets <<<"$row"
  for seed in $(seq "$first" $((first + count - 1))); do
    run="$out/$name-$seed"
    [ -f "$run/drive.json" ] && continue
    yaml="$out/scenarios/$name-$seed.yaml"
    {
      echo "description: bench-closed-loop.sh, $name"
      echo "scene: $scene"
      echo "seed: $seed"
      echo "laps: 1"
      if [ -n "$fault" ]; then echo "faults:"; echo "$fault"; fi
    } >"$yaml"
    # shellcheck disable=SC2086  # $sets is a list of arguments
    "$galio" drive "$yaml" --out "$run" --overwrite --quiet $sets >"$run.log" 2>&1 ||
      { status=$?; [ "$status" -eq 3 ] || echo "$name seed $seed: exit $status (see $run.log)" >&2; }
  done
done

python3 - "$out" "$first" "$count" <<'EOF'
import json, os, statistics, sys
out, first, count = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
names = ["industrial", "industrial-truth", "harbor", "harbor-truth", "gps-jump-80m-10s",
         "gps-outage-60s", "lidar-blackout-2s", "packet-loss-10pct"]
print(f"closed loop, seeds {first}..{first + count - 1}: median / worst (seed)")
print(f"{'drive':20} {'done':>5} {'coll':>5} {'stop':>5} {'xtrack mean m':>18} {'xtrack max m':>18}"
      f" {'loc max m':>18} {'clearance m':>18} {'real time':>16}")
def fmt(values, worst_is_max=True):
    if not values: return "-"
    pick = max if worst_is_max else min
    v, seed = pick(values)
    med = statistics.median(x for x, _ in values)
    return f"{med:6.3f} / {v:6.3f} ({seed})"
for name in names:
    rows = []
    for seed in range(first, first + count):
        path = os.path.join(out, f"{name}-{seed}", "drive.json")
        if os.path.exists(path):
            rows.append((seed, json.load(open(path))))
    if not rows: continue
    done = sum(d["completed"] for _, d in rows)
    coll = sum(d.get("collision", False) for _, d in rows)
    stop = sum(d["safe_stop"] for _, d in rows)
    col = lambda k: [(d[k], s) for s, d in rows]
    rt = [(d["real_time_factor"], s) for s, d in rows]
    print(f"{name:20} {done:>2}/{len(rows):<2} {coll:>5} {stop:>5} {fmt(col('cross_track_mean_m')):>18}"
          f" {fmt(col('cross_track_max_m')):>18} {fmt(col('localization_max_m')):>18}"
          f" {fmt(col('clearance_min_m'), False):>18} {fmt(rt, False):>16}x")
print("targets: industrial xtrack mean <= 0.10 m, max <= 0.30 m; harbor max <= 0.50 m; the four"
      " faults max <= 0.50 m; no collision; all complete; >= 10x real time")
print(f"runs: {out}")
EOF
