#!/usr/bin/env bash
# Installs what is needed, builds, and runs every test. This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/install-deps.sh
bash ci/build.sh
cd build
ctest --output-on-failure --timeout 300 -j "${JOBS:-$(nproc)}"
cd ..
# Every device parser under libFuzzer for a few seconds (FUZZ_SECONDS each).
bash ci/fuzz.sh "${FUZZ_SECONDS:-5}"
