#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (one per fuzz/*_fuzz.cc) with clang, AddressSanitizer
# and coverage instrumentation into build/fuzz, then runs each for SECONDS (default 10) and
# prints its executions. A crash, leak, sanitizer report or an input that runs longer than
# 5 s (a hang) stops the script naming the target; the input is kept in build/fuzz/artifacts/.
# The corpus grows across runs in build/fuzz/corpus/<target>/. Usage: bash ci/fuzz.sh [SECONDS]
# (FUZZ_BUILD_DIR=DIR builds elsewhere, e.g. beside another run on a shared machine.)
# The normal build and tests (ci/build.sh, ci/test.sh) do not use clang.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2
  exit 2
fi
if ! command -v clang++ >/dev/null; then
  # Only fuzzing needs clang (libFuzzer ships with its runtime, libclang-rt-*-dev).
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "fuzz.sh: installing clang"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends clang
fi
bash ci/install-deps.sh >/dev/null

build="${FUZZ_BUILD_DIR:-build/fuzz}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DGALIO_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g1" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g" >/dev/null
cmake --build "$build" --target galio_fuzz --parallel "${JOBS:-$(nproc)}"

mkdir -p "$build/artifacts"
shopt -s nullglob
targets=("$build"/fuzz/*_fuzz)
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz.sh: no targets built (no fuzz/*_fuzz.cc?)" >&2
  exit 1
fi
for exe in "${targets[@]}"; do
  name="$(basename "$exe")"
  corpus="$build/corpus/$name"
  mkdir -p "$corpus"
  log="$build/$name.log"
  if ! "$exe" "$corpus" -max_total_time="$seconds" -timeout=5 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$name-" >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    echo "fuzz.sh: $name FAILED (log $log, input in $build/artifacts/)" >&2
    exit 1
  fi
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  echo "$name: ${runs:-?} executions in ${seconds} s, no crash, leak or hang"
done
