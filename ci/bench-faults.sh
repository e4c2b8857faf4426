#!/usr/bin/env bash
# Benchmark (not a test): issue 16's faults of a real drive, each injected into the whole route
# (ci/inject-fault.py), run through the GPS-aided `galio estimate --no-map`, against the clean
# run of the same seed. Per scene and fault, over the seeds: how many runs completed, the
# SE(3)-aligned mean and max position error (`galio evaluate --align se3`) and its ratio to the
# clean run's, as the median and the WORST over the seeds (each figure's largest, and the seed
# of the largest mean), and the events the runs reported (RUN/events.csv, count by kind: the
# range over the seeds). A fault the input checks refuse (index.csv out of order) is not a
# run: its exit status and message.
# Usage: ci/bench-faults.sh [FIRST_SEED] [COUNT] [SCENES...]
#        (default: seeds 1..5, industrial harbor)
# BENCH_DIR: where the clean datasets are looked for (BENCH_DIR/SCENE-SEED, e.g. /work/bench's
#   harbor seeds); never written. A dataset not there is simulated into FAULTS_DIR/data.
# FAULTS_DIR: the faulted copies (hard links to the clean files but for the file the fault
#   changes: little disk; same file system as the datasets), the runs and the results (default:
#   a temporary folder). A second call with the same FAULTS_DIR reuses what is there: only the
#   missing runs are made, so an interrupted benchmark resumes. TABLE_ONLY=1: no run, the tables
#   of the results there are.
set -euo pipefail
cd "$(dirname "$0")/.."
galio="$(readlink -f "${GALIO:-./build/apps/galio}")"
inject="$PWD/ci/inject-fault.py"
first="${1:-1}"
count="${2:-5}"
shift $(($# < 2 ? $# : 2))
scenes=("$@"); [ ${#scenes[@]} -eq 0 ] && scenes=(industrial harbor)
bench="${BENCH_DIR:-}"
work="${FAULTS_DIR:-$(mktemp -d)}"
mkdir -p "$work/data" "$work/runs" "$work/results"

# name|inject-fault.py arguments. On the dataset clock: the GPS faults from 80 s (the 120 s ones
# end at 200 s, before the shorter industrial route's end at 241 s), the others at 100 s.
FAULTS=(
  "imu-gap-0.1|imu-gap --t0 100 --duration 0.1"
  "imu-gap-2|imu-gap --t0 100 --duration 2"
  "pcd-broken-5|pcd-broken --t0 60 --spacing 30"
  "index-swap|index-swap --t0 100"
  "index-dup|index-dup --t0 100"
  "gps-jump-40s|gps-jump --t0 80 --duration 40 --jump 100"
  "gps-jump-120s|gps-jump --t0 80 --duration 120 --jump 100"
  "gps-ramp|gps-ramp --t0 80 --duration 120 --ramp 0.5 --max 30"
  "gps-outage-60s|gps-outage --t0 80 --duration 60"
  "lidar-gap-3s|lidar-gap --t0 100 --duration 3"
  "nmea-garbage|nmea-garbage --every 10"
)

# One fault's line of the table, from "seed status mean max events c_status c_mean c_max c_events"
# per seed (ok runs only in the figures): each figure's median and worst (largest) over the
# seeds, and the seed of the worst mean.
TABLE_AWK='
function median(a, n,   i, j, t) {
  for (i = 2; i <= n; ++i) for (j = i; j > 1 && a[j - 1] > a[j]; --j) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
  return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
{
  ++n
  if ($2 != "ok") { ++bad; why = $2; next }
  ++k; mean[k] = $3; mx[k] = $4; ratio[k] = $6 == "ok" ? $3 / $7 : 0
  if (k == 1 || $3 > wmean) { wmean = $3; worst = $1 }
  if (k == 1 || $4 > wmax) wmax = $4
  if (k == 1 || ratio[k] > worst_ratio) worst_ratio = ratio[k]
  split($5 == "-" ? "" : $5, ev, ",")
  for (i in ev) { split(ev[i], kv, "="); cnt[kv[1], k] = kv[2]; kinds[kv[1]] = 1 }
}
END {
  if (n == 0) exit
  runs = (k + 0) "/" n
  gsub("~", " ", why); sub(/^exit-/, "exit ", why); sub(/:/, ": ", why)
  if (k == 0) { printf "%-15s %-5s %s\n", name, runs, "not a run: " why; exit }
  for (i = 1; i <= k; ++i) { m1[i] = mean[i]; m2[i] = mx[i]; m3[i] = ratio[i] }
  e = ""
  for (kind in kinds) {
    lo = 1e9; hi = 0
    for (i = 1; i <= k; ++i) { c = cnt[kind, i] + 0; lo = c < lo ? c : lo; hi = c > hi ? c : hi }
    e = e sprintf("%s%s %s", e == "" ? "" : ", ", kind, lo == hi ? lo : lo "-" hi)
  }
  printf "%-15s %-5s %7.3f / %7.3f s%-3d %8.3f / %8.3f   %5.2f / %5.2f   %s%s\n", name, runs,
    median(m1, k), wmean, worst, median(m2, k), wmax, median(m3, k), worst_ratio, e == "" ? "none" : e,
    bad ? "; " bad " not run: " why : ""
}'

dataset() {  # scene seed -> the clean dataset's folder (simulated into FAULTS_DIR if missing)
  local d="$bench/$1-$2"
  [ -n "$bench" ] && [ -f "$d/meta.yaml" ] && { echo "$d"; return; }
  d="$work/data/$1-$2"
  if [ ! -f "$d/meta.yaml" ]; then
    "$galio" simulate --scene "$1" --seed "$2" --no-render --threads 1 --out "$d" \
      --overwrite >"$d.log" 2>&1 || { cat "$d.log" >&2; return 1; }
  fi
  echo "$d"
}

# data run truth -> one result line: "status mean max events" (events: kind=count,... or -;
# status: ok, or exit-N:the error line, its spaces as ~)
estimate() {
  local data=$1 run=$2 truth=$3 rc=0
  "$galio" estimate "$data" --out "$run" --overwrite --no-map >"$run.log" 2>&1 || rc=$?
  if [ "$rc" -ne 0 ]; then
    local why; why=$(grep -m1 -i "error" "$run.log" | sed -e 's/^galio: error: //' -e "s|$data/||g")
    why="${why:-see $run.log}"
    echo "exit-$rc:${why// /\~} nan nan -"
    return
  fi
  local err events
  err=$("$galio" evaluate --truth "$truth" --estimate "$run/trajectory.tum" --align se3 |
    awk '/^position \[m\]/ {print $5, $3}')
  events=$(tail -n +2 "$run/events.csv" | cut -d, -f2 | sort | uniq -c |
    awk '{printf "%s%s=%d", (NR > 1 ? "," : ""), $2, $1}')
  echo "ok $err ${events:--}"
}

one_seed() {  # scene seed: the clean run and each fault's, results/SCENE-SEED-NAME
  local scene=$1 seed=$2 data; data=$(dataset "$scene" "$seed")
  local res="$work/results/$scene-$seed"
  [ -s "$res-clean" ] || estimate "$data" "$work/runs/$scene-$seed-clean" "$data/ground_truth.tum" >"$res-clean"
  for f in "${FAULTS[@]}"; do
    local name="${f%%|*}" args="${f#*|}" copy="$work/data/$scene-$seed-${f%%|*}"
    [ -s "$res-$name" ] && continue
    [ -d "$copy" ] || python3 "$inject" "$data" "$copy" $args >/dev/null
    estimate "$copy" "$work/runs/$scene-$seed-$name" "$data/ground_truth.tum" >"$res-$name"
    echo "  $scene seed $seed $name: $(cat "$res-$name")" >&2
  done
}

table() {  # scene: per fault over the seeds, median and worst
  local scene=$1
  echo "== $scene, seeds $first..$((first + count - 1)): GPS-aided estimate --no-map, SE(3)-aligned position error [m]"
  echo "   median / worst over the seeds (sN: the seed of the worst mean); ratio: the mean over the clean run's"
  printf "%-15s %-5s %-22s %-19s  %-21s %s\n" fault runs "mean: median / worst" \
    "max: median / worst" "ratio: median / worst" \
    "events (range over the seeds)"
  for name in clean "${FAULTS[@]%%|*}"; do
    for ((s = first; s < first + count; ++s)); do
      local r="$work/results/$scene-$s-$name" c="$work/results/$scene-$s-clean"
      [ -s "$r" ] && [ -s "$c" ] && echo "$s $(cat "$r") $(cat "$c")"
    done | awk -v name="$name" "$TABLE_AWK"
  done
}

echo "bench-faults: $galio; datasets from ${bench:+$bench, else }$work/data; runs in $work" >&2
if [ -z "${TABLE_ONLY:-}" ]; then
  for ((seed = first; seed < first + count; ++seed)); do
    for scene in "${scenes[@]}"; do one_seed "$scene" "$seed"; done
  done
fi
for scene in "${scenes[@]}"; do table "$scene"; echo; done
