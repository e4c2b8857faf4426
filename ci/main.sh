#!/usr/bin/env bash
# Installs what is needed, builds, and runs the main job: `galio run` on the industrial scene
# (simulate, estimate with and without GPS, evaluate, report) into out/run.
# Extra arguments go to `galio run` (e.g. --scene harbor --seed 3, --duration 60).
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
bash ci/build.sh
./build/apps/galio run --out out/run --overwrite "$@"
