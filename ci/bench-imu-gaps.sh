#!/usr/bin/env bash
# Usage: ci/bench-imu-gaps.sh GALIO DATASET OUT [T0_S] [GAPS_S...]
# The IMU-gap benchmark of issue 16: DATASET (a full drive, e.g. /work/data/industrial-21)
# copied with hard links into OUT/gap-G with the imu.csv rows inside (T0, T0 + G) cut out
# (ci/inject-fault.py imu-gap),
# `galio estimate` with and without GPS on each and on the clean drive, and the SE(3)-aligned
# position error of each trajectory.tum against the truth, next to the clean run's.
# Defaults: T0 = 100 s, gaps 0.1 0.5 2 s.
set -euo pipefail
inject="$(dirname "$(readlink -f "$0")")/inject-fault.py"
galio="$(readlink -f "$1")"; data="$(readlink -f "$2")"; out="$3"; shift 3
t0="${1:-100}"; [ $# -gt 0 ] && shift
gaps=("$@"); [ ${#gaps[@]} -eq 0 ] && gaps=(0.1 0.5 2)
mkdir -p "$out"
mean_error() {  # $1 trajectory: "mean max" of the SE(3)-aligned position error [m]
  "$galio" evaluate --truth "$data/ground_truth.tum" --estimate "$1" |
    awk '/^position \[m\]/ {print $5, $3}'
}
run() {  # $1 dataset, $2 run folder, $3 mode
  local flags=(--no-map --overwrite); [ "$3" = nogps ] && flags+=(--no-gps)
  "$galio" estimate "$1" --out "$2" "${flags[@]}" > "$2.log" 2>&1 ||
    { echo "bench-imu-gaps: $2 failed (see $2.log)"; return 1; }
}
printf "%-8s %-6s %-22s %-22s %s\n" gap_s mode "mean/max error [m]" "clean mean/max [m]" events
for mode in gps nogps; do
  run "$data" "$out/clean-$mode" "$mode"
  clean=$(mean_error "$out/clean-$mode/trajectory.tum")
  for g in "${gaps[@]}"; do
    d="$out/gap-$g"
    if [ ! -f "$d/imu.csv" ]; then
      rm -rf "$d"
      python3 "$inject" "$data" "$d" imu-gap --t0 "$t0" --duration "$g" >/dev/null
    fi
    run "$d" "$out/run-$g-$mode" "$mode" || continue
    events=$(tail -n +2 "$out/run-$g-$mode/events.csv" | cut -d, -f2,3,4 | tr '\n' ' ')
    printf "%-8s %-6s %-22s %-22s %s\n" "$g" "$mode" "$(mean_error "$out/run-$g-$mode/trajectory.tum")" \
      "$clean" "$events"
  done
done
