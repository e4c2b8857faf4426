#!/usr/bin/env bash
# Builds galio and its tests with AddressSanitizer and UndefinedBehaviorSanitizer (GCC, -O1,
# line-table debug info, assertions on) into a separate folder, build-asan, and runs the tests
# there. Any sanitizer finding fails the test that made it: ASan stops at the first error,
# UBSan is built with -fno-sanitize-recover, and LeakSanitizer reports leaks at exit. The suppressions in
# ci/lsan.supp and ci/ubsan.supp cover only system libraries built without sanitizers, each
# entry with the reason; galio's own code is never suppressed.
# Usage: bash ci/sanitize.sh [CTEST ARGS...]. Without arguments it runs CI's share (below);
# SANITIZE_ALL=1 runs the whole suite (slow and whole-drive tests included: 45 minutes on 2
# cores, 31 of them the 493 tests) but the VLPGrabber oracle tests (the libpcap leak below);
# `-R .` runs every test.
# ASAN_BUILD_DIR=DIR builds elsewhere; JOBS=N sets the parallelism.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
build="${ASAN_BUILD_DIR:-build-asan}"

generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja); fi
if [ -f "$build/CMakeCache.txt" ] &&
    ! grep -q "CMAKE_HOME_DIRECTORY:INTERNAL=$root$" "$build/CMakeCache.txt"; then
  rm -rf "$build"  # a cache from another checkout would point at the wrong sources
fi

# The same options for the build (gtest_discover_tests runs every test executable to list its
# cases) and for the tests.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:strict_init_order=1:detect_stack_use_after_return=0:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/ci/ubsan.supp"
# Tests that wait on galio's own work stretch the wait by this (tests/live_hil_test.cc): after
# SIGINT the live run's final whole-drive solve and outputs took 27.8 s here, 1-2 s in Release.
export GALIO_TEST_TIME_SCALE=10

# -g1: line tables only, enough for the sanitizers' stack traces; full -g made this folder
# 6.6 GB, and CI's disk ran out building it.
flags="-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
# ccache keys independent of where the clone is (CI clones afresh into another folder): paths
# relative to the repository, and the build folder left out of the hash of these -g objects.
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
# CMake's launcher setting (CMakeLists.txt) puts ccache in front of the compiler, as in
# ci/build.sh; the sanitizer flags are part of ccache's key, so these objects never mix with
# the normal build's.
cmake -S . -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS_DEBUG="$flags" -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
elapsed() { awk -v start="$1" -v now="$(date +%s.%N)" 'BEGIN { printf "%.1f", now - start }'; }
start=$(date +%s.%N)
cmake --build "$build" --parallel "${JOBS:-$(nproc)}"
build_s=$(elapsed "$start")

# CI's share: every test but those that take the most time. The code runs 4 to 22 times
# slower here than in the Release build (test executables timed on a quiet machine:
# gnss_framer 4.0x, voxel_map 7.0x, vlp16_assembler 7.6x, voxel_traversal 22x,
# imu_preintegration 22x; the cost is -O1, Eigen's index assertions and UBSan's checks in the
# inner loops), so the whole suite (540 s of test time in Release) would take 20-60 minutes on
# 2 cores. Left out:
# the `slow` label (77 s in Release: each case over 5 s), the five whole-drive odometry tests
# (20-50 s each), RunCli's two full `galio run`s (17-24 s) and LiveHil's three streamed drives
# (7-22 s; they stream in real time, so the slower estimator falls behind the stream and the
# test measures the sanitizer, not galio), and GpsFaultsBlock's two cases on a 111 s drive
# (three whole-drive runs each, 12-25 s), and the closed-loop scenario suite (scenario.*: 15
# drives of 45 s to 5 min, 128 s in Release; the closed-loop code runs in closed_loop_test's
# short drives here), and the map-reuse cases on the block (RelocalizationBlock: each process
# simulates two sessions and builds a map before its case, 200-240 s here; one case, the
# tracker searching again after a reset, stays, so the relocaliser, the tracker and the map
# file's reading run under the sanitizers). The CLI tests' error paths and short simulations
# stay.
# Also left out: the tests that read a capture with PCL's VLPGrabber (the oracle, not
# galio): LeakSanitizer reports 2.9 KB in 4 blocks allocated inside libpcap under PCL's reader
# thread, while galio's own pcap reader and writer tests pass with leak checking on; a libpcap
# suppression would also hide a missing pcap_close in galio, so they are excluded instead.
reloc='RelocalizationBlock\.(Finds|AGpsPrior|Rejects|MapLocate|EstimateInTheMap|Extending|Merging|TheClosedLoop)'
oracle='Vlp16PclOracle\.RevolutionsMatch|Vlp16SimulatePcap\.VlpGrabberReads|Rates/Vlp16PclOracleRate\.'
# SANITIZE_ALL=1: everything else, once (not CI's default: it is the time of the whole suite
# multiplied by the slowdown above; a whole drive takes up to 10 minutes there, hence the timeout).
timeout=300
if [ "$#" -eq 0 ] && [ "${SANITIZE_ALL:-0}" = 1 ]; then
  set -- -E "^($oracle)"
  timeout=1500
elif [ "$#" -eq 0 ]; then
  set -- -LE slow -E "^(OdometryBlockTest\.|GpsFaultsBlock\.|RunCli\.(SameRequest|ShortBlock)|LiveHil\.(Streamed|Recorded|Sigint)|scenario\.|$reloc|$oracle)"
fi

start=$(date +%s.%N)
status=0
(cd "$build" && ctest --output-on-failure --timeout "$timeout" -j "${JOBS:-$(nproc)}" "$@") || status=$?
echo "sanitize: build ${build_s} s, ctest $(elapsed "$start") s$([ "$status" -eq 0 ] || echo ", FAILED")"
exit "$status"
