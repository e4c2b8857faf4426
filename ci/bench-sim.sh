#!/usr/bin/env bash
# Benchmark (not a test): simulator speed on the industrial scene, in simulated seconds per
# wall second, on one thread and on two. Usage: ci/bench-sim.sh [SEED] [DURATION_S]
set -euo pipefail
cd "$(dirname "$0")/.."
seed="${1:-11}"
duration="${2:-0}"
dur=()
if [ "$duration" != "0" ]; then dur=(--duration "$duration"); fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for threads in 1 2; do
  echo "== industrial, seed $seed, $threads thread(s)"
  "${GALIO:-./build/apps/galio}" simulate --scene industrial --seed "$seed" "${dur[@]}" --threads "$threads" \
    --no-render --out "$tmp/t$threads" 2>/dev/null | tail -1
  rm -rf "$tmp/t$threads"
done
