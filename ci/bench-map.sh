#!/usr/bin/env bash
# Map reuse benchmark (issue 19): a map built from one whole-route session, extended with
# N-1 more sessions of the same world (other sensor noise and receiver errors, other traffic,
# days and hours apart, each starting at another place on the route) by
# `galio estimate --map MAP --extend`, then one later drive localised in it. Prints:
#  - the map's absolute ENU error (its keyframes against the truth) after 1 and after N sessions,
#    with the georeference's uncertainty as the map reports it;
#  - the later drive's absolute ENU error, and how far it is from the map's;
#  - each drive's position error in the map's frame (`galio evaluate --in-map`: the map's own
#    shape error included), the later drive's and the worst session's (the sessions' agreement
#    in the one map), and the tracker's time per revolution.
# Usage: OUT=DIR [GALIO=bin] bash ci/bench-map.sh [SESSIONS] [SCENE] [SEED]  (10 industrial 301)
set -euo pipefail
cd "$(dirname "$0")/.."
n="${1:-10}"
scene="${2:-industrial}"
seed="${3:-301}"
out="${OUT:-$(mktemp -d)}"
galio=${GALIO:-./build/apps/galio}
mkdir -p "$out"
map="$out/map"

# Session i's dataset: the same world (scene seed), its own noise seed, day and start place.
simulate() {
  local i=$1 dir=$2
  local day start
  day=$(printf "2026-06-%02dT%02d:%02d:00Z" $((1 + i * 2)) $(((i * 7) % 24)) $(((i * 13) % 60)))
  start=$(awk -v s="$i" 'BEGIN { srand(s * 104729); printf "%.0f", rand() * 1000 }')
  [ "$i" = 1 ] && start=0
  "$galio" simulate --scene "$scene" --seed $((seed * 100 + i)) --no-render --overwrite \
    --set session.scene_seed="$seed" --set session.route_start_m="$start" \
    --set session.shuffle_traffic=true --set start_time_utc="$day" --out "$dir" \
    > "$dir.simulate.log" 2>&1
}
# The mean position error of a run's trajectory_map.tum in the map's frame.
in_map_error() {
  "$galio" evaluate --truth "$1/ground_truth.tum" --estimate "$2/trajectory_map.tum" \
    --in-map "$map" | awk '/^position/ { print $5 }'
}
abs_error() {  # the mean absolute ENU error of a run's trajectory.tum
  "$galio" evaluate --truth "$1/ground_truth.tum" --estimate "$2/trajectory.tum" --align none |
    awk '/^position/ { print $5 }'
}
map_abs_error() {
  "$galio" map info "$map" --check-truth | awk '/^truth:/ { print $9 }'
}

if [ ! -f "$map/map.yaml" ]; then
  simulate 1 "$out/data-1"
  "$galio" estimate "$out/data-1" --overwrite --out "$out/run-1" > "$out/run-1.log" 2>&1
  rm -rf "$map"
  cp -r "$out/run-1/map" "$map"
fi
one=$(map_abs_error)
echo "session,in_map_error_m,track_ms,keyframes_added,duplicates,inter_session_edges,map_abs_error_m" \
  > "$out/sessions.csv"
echo "1,,,,,,$one" >> "$out/sessions.csv"
worst=0
for i in $(seq 2 "$n"); do
  simulate "$i" "$out/data-$i"
  "$galio" estimate "$out/data-$i" --map "$map" --extend --overwrite --out "$out/run-$i" \
    > "$out/run-$i.log" 2>&1
  e=$(in_map_error "$out/data-$i" "$out/run-$i")
  ms=$(sed -n 's/.* \([0-9.]*\) ms per tracked revolution.*/\1/p' "$out/run-$i.log")
  read -r added dup inter < <(sed -n \
    's/.*: \([0-9]*\) keyframes added, \([0-9]*\) of places it had dropped, \([0-9]*\) inter-session.*/\1 \2 \3/p' \
    "$out/run-$i.log")
  echo "$i,$e,$ms,$added,$dup,$inter,$(map_abs_error)" >> "$out/sessions.csv"
  worst=$(awk -v a="$worst" -v b="$e" 'BEGIN { print (b > a ? b : a) }')
  rm -rf "$out/data-$i/lidar"  # 1 GB a session; the truth and the run stay
done
merged=$(map_abs_error)
later=$((n + 1))
simulate "$later" "$out/data-$later"
"$galio" estimate "$out/data-$later" --map "$map" --overwrite --out "$out/run-$later" \
  > "$out/run-$later.log" 2>&1
later_in_map=$(in_map_error "$out/data-$later" "$out/run-$later")
later_abs=$(abs_error "$out/data-$later" "$out/run-$later")
later_ms=$(sed -n 's/.* \([0-9.]*\) ms per tracked revolution.*/\1/p' "$out/run-$later.log")
rev_ms=$(awk -F, 'NR > 1 { print $2 }' "$out/run-$later/timing.csv" | sort -n |
  awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
"$galio" map info "$map" --check-truth > "$out/map-info.txt"
echo "map reuse on $scene (scene seed $seed, $n sessions):"
echo "  map's absolute ENU error: $one m from 1 session, $merged m from $n (target <= 1.2)"
grep "uncertainty" "$out/map-info.txt"
echo "  later drive in the map: absolute ENU error $later_abs m ($(awk -v a="$later_abs" \
  -v b="$merged" 'BEGIN { d = a - b; printf "%.3f", d < 0 ? -d : d }') m from the map's; target 0.1)"
echo "  later drive in the map's frame: $later_in_map m mean (target <= 0.05); worst session $worst m (target <= 0.05)"
echo "  tracker $later_ms ms per tracked revolution (median); whole revolution $rev_ms ms (median, target <= 6)"
echo "  per session: $out/sessions.csv; the map: $out/map-info.txt"
