#!/usr/bin/env bash
# Installs what is needed, builds, and runs the main job on the industrial scene.
# Extra arguments go to `galio simulate` (e.g. --scene harbor --seed 3).
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
bash ci/build.sh
./build/apps/galio simulate --scene industrial --seed 1 --out out/industrial --overwrite "$@"
