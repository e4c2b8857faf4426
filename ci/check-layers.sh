#!/usr/bin/env bash
# Checks the library layers in CMake's own target graph: the libraries a tool that only decodes,
# models a sensor, evaluates or draws needs must not pull in the solver or the simulator.
# Usage: ci/check-layers.sh [BUILD_DIR]   (default: build; configured by ci/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
graph="$(mktemp -d)"
trap 'rm -rf "$graph"' EXIT
cmake --graphviz="$graph/g.dot" "$build" >/dev/null 2>&1
# library: the dependencies it must not have, as an extended regex over the graph's labels
declare -A forbidden=(
  [galio_common]='ceres|mujoco|embree|yaml|pcap|cairo|galio_'
  [galio_evaluation]='ceres|mujoco|embree|yaml|pcap|cairo|galio_(estimator|sim|drivers|report)'
  [galio_drivers]='ceres|mujoco|embree|cairo|galio_(estimator|sim|report|sensor_models)'
  [galio_sensor_models]='ceres|mujoco|embree|cairo|galio_(estimator|sim|report|drivers)'
  [galio_report]='ceres|mujoco|embree|galio_(estimator|sim|drivers|sensor_models)'
  [galio_estimator]='mujoco|embree|yaml|pcap|cairo|galio_(sim|drivers|report|sensor_models)'
  [galio_pipeline]='mujoco|embree|cairo|galio_(sim|report|closed_loop)'
  [galio_sim]='galio_(pipeline|closed_loop)'
)
status=0
for lib in "${!forbidden[@]}"; do
  file="$graph/g.dot.$lib"
  if [ ! -f "$file" ]; then echo "check-layers: no target $lib in $build" >&2; status=1; continue; fi
  # the labels of the nodes below the library itself (the first label is the library)
  bad=$(grep -o 'label = "[^"]*"' "$file" | sed 's/label = "\(.*\)"/\1/' | tail -n +2 |
        grep -iE "${forbidden[$lib]}" | grep -v "^galio_warnings$" | sort -u | tr '\n' ' ' || true)
  if [ -n "$bad" ]; then
    echo "check-layers: $lib depends on $bad" >&2
    status=1
  else
    echo "check-layers: $lib ok"
  fi
done
exit $status
