#!/usr/bin/env bash
# The test command (CI): installs what is missing, then
#   1. Release build and the whole suite through ctest;
#   2. the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer (build/asan);
#   3. the libFuzzer target for a short fixed time, a process a core (scripts/fuzz.sh, build/fuzz).
# Exits non-zero on any failure; prints the time of each stage. Usage: scripts/test.sh
# Environment: MERGE_BUILD_DIR (Release build dir, default build/release), MERGE_FUZZ_SECONDS
# (default 30, on every core), MERGE_SKIP_ASAN=1 / MERGE_SKIP_FUZZ=1 to leave a stage out locally.
# Budget: the whole script stays under 30 minutes from a clean checkout on the 2-core CI machine
# (measured stage times in docs/performance.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
stage_start=$SECONDS
stage() {
  echo "test.sh: $1 took $((SECONDS - stage_start)) s (total $SECONDS s)"
  stage_start=$SECONDS
}
scripts/setup.sh
stage setup

build=${MERGE_BUILD_DIR:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
stage "release build"
# Tests must not depend on a display: the figures and the offscreen GUI use OSMesa.
env -u DISPLAY ctest --test-dir "$build" --output-on-failure -j2
stage "release tests"

if [ "${MERGE_SKIP_ASAN:-0}" != 1 ]; then
  # Every test runs here, the OpenGL (OSMesa) and GUI tests included: app/render compiles Dear
  # ImGui's GL loader from a patched copy of Debian's header (cmake/PatchImGuiLoader.cmake).
  # The benchmarks are not tests and are not built. Leaks inside Mesa/LLVM and fontconfig, if
  # any, are suppressed by scripts/lsan.supp, nothing of ours.
  # -O1 -g1 (line tables): about half the compile time of -O2 -g, with stack traces that name
  # files and lines; the planner's own sources stay at -O2 (core/CMakeLists.txt) so that the
  # campaigns' hot loop is not slowed down. A unity build (batches of a target's sources) takes
  # 40 % less compiler time; the Release build above compiles every file alone, as users do.
  cmake -S . -B build/asan -DMERGE_STUDIO_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DMERGE_STUDIO_BUILD_BENCH=OFF -DCMAKE_UNITY_BUILD=ON
  cmake --build build/asan -j2
  stage "asan build"
  export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
  env -u DISPLAY ctest --test-dir build/asan --output-on-failure -j2 ${MERGE_ASAN_CTEST_ARGS:-}
  stage "asan tests"
  unset ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS
fi

if [ "${MERGE_SKIP_FUZZ:-0}" != 1 ]; then
  scripts/fuzz.sh "${MERGE_FUZZ_SECONDS:-30}"
  stage "fuzz build and run"
fi
echo "test.sh: all stages passed in $SECONDS s"
