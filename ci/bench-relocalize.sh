#!/usr/bin/env bash
# Relocalisation benchmark (issue 19, "Global relocalisation"): a map from one whole-route
# session, then N short sessions of the same world (other sensor noise, other traffic, another
# day) starting at random places along the route, every other one standing and the rest
# already moving, each located in the map with no pose guess (the harbor, where the LiDAR
# sees little, with the GPS prior). Prints how many were taken (relocalization_confirmer.h)
# within 3 s of their first revolution and how many taken were wrong (over 1 m or 2 deg from the
# truth), and of the single attempts how many found a place and how many of those were wrong.
# Usage: OUT=DIR bash ci/bench-relocalize.sh [SCENE] [N] [MAP_SEED]   (default industrial 100 101)
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-industrial}"
n="${2:-100}"
map_seed="${3:-101}"
out="${OUT:-$(mktemp -d)}"
galio=${GALIO:-./build/apps/galio}
mkdir -p "$out"
prior=()
[ "$scene" = harbor ] && prior=(--gps-prior)

if [ ! -f "$out/map-run/map/map.yaml" ]; then
  "$galio" simulate --scene "$scene" --seed "$map_seed" --no-render --overwrite \
    --out "$out/map-data" > "$out/map-simulate.log" 2>&1
  "$galio" estimate "$out/map-data" --overwrite --out "$out/map-run" > "$out/map-estimate.log" 2>&1
fi
length=$(awk '/^route_length_m:/ {print $2}' "$out/map-data/meta.yaml")
"$galio" map info "$out/map-run/map" | sed -n '1,6p'

found3=0; wrong=0; attempts=0; found_attempts=0
: > "$out/starts.csv"
echo "start,route_start_m,moving,first_taken_s,found,attempts,taken_wrong,ms_median" >> "$out/starts.csv"
for i in $(seq 1 "$n"); do
  start=$(awk -v s="$i" -v l="$length" 'BEGIN { srand(s * 7919); printf "%.1f", rand() * l }')
  moving=$((i % 2))
  static=(); [ "$moving" = 1 ] && static=(--set vehicle.static_start_s=0)
  day=$(printf "2026-06-%02dT%02d:15:00Z" $((2 + i % 27)) $((i % 24)))
  session="$out/session"
  "$galio" simulate --scene "$scene" --seed $((1000 + i)) --no-render --overwrite --duration 8 \
    --set session.scene_seed="$map_seed" --set session.route_start_m="$start" \
    --set session.shuffle_traffic=true --set start_time_utc="$day" "${static[@]}" \
    --out "$session" > /dev/null 2>&1
  "$galio" map locate "$out/map-run/map" "$session" --every 2 --check-truth "${prior[@]}" \
    --out "$out/start-$i.csv" 2> "$out/start-$i.log"
  first=$(sed -n 's/.*taken first at t = [0-9.]* s, \([0-9.]*\) s after the first revolution.*/\1/p' \
    "$out/start-$i.log")
  # found attempts, attempts, taken ones more than 1 m or 2 deg off, found ones that far off
  read -r f a w fw < <(awk -F, 'NR > 1 { a++; if ($2 == "found") { f++; bad = $16 > 1 || $17 > 2
      if ($3 == 1 && bad) w++; if (bad) fw++ } } END { printf "%d %d %d %d\n", f, a, w, fw }' \
      "$out/start-$i.csv")
  found_wrong=$((${found_wrong:-0} + fw))
  ms=$(awk -F, 'NR > 1 { print $15 }' "$out/start-$i.csv" | sort -n |
    awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
  attempts=$((attempts + a)); found_attempts=$((found_attempts + f)); wrong=$((wrong + w))
  if [ -n "$first" ] && awk -v x="$first" 'BEGIN { exit !(x <= 3.0) }'; then found3=$((found3 + 1)); fi
  echo "$i,$start,$moving,${first:-never},$f,$a,$w,$ms" >> "$out/starts.csv"
done
ms_all=$(awk -F, 'FNR > 1 && $2 != "outcome" { print $15 }' "$out"/start-*.csv | sort -n |
  awk '{ v[NR] = $1 } END { printf "%.1f / %.1f", v[int((NR + 1) / 2)], v[int(NR * 0.99)] }')
echo "relocalisation on $scene (map seed $map_seed, $n starts, ${prior[*]:-no prior}):"
echo "  taken within 3 s of the first revolution: $found3 of $n"
echo "  taken wrong (over 1 m or 2 deg from the truth): $wrong"
echo "  attempts found: $found_attempts of $attempts, of which wrong: ${found_wrong:-0} (not taken unless 3 in a row agreed)"
echo "  time per attempt, median / p99: $ms_all ms"
echo "  per start: $out/starts.csv"
