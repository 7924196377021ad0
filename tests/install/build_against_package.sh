#!/usr/bin/env bash
# ctest Install.ExamplesBuildAgainstTheInstalledPackage: installs the build tree into a
# temporary prefix, builds examples/ as a separate project that only does
# find_package(MergeStudio) (tests/install/consumer), and runs two of the examples built so.
# Usage: build_against_package.sh BUILD_DIR SOURCE_DIR CXX_COMPILER [CXX_FLAGS]
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
cxx=$3
flags=${4:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/merge-package-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" --component dev > "$work/install.log"
[ ! -e "$work/prefix/bin/merge-studio" ] || fail "the dev component must not hold the program"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DMERGE_EXAMPLES_DIR="$source/examples" > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; fail "find_package(MergeStudio) failed"; }
cmake --build "$work/consumer" -j2 > "$work/build.log" 2>&1 ||
  { cat "$work/build.log"; fail "the examples do not build against the installed package"; }
out=$("$work/consumer/examples/example_01_one_plan")
echo "$out"
grep -q "^feasible: V = " <<< "$out" || fail "example_01_one_plan: no feasible plan"
out=$("$work/consumer/examples/example_03_custom_predictor")
echo "$out"
grep -q "^braking .*first jerk" <<< "$out" || fail "example_03_custom_predictor failed"
echo "examples built against the installed package (find_package(MergeStudio)) and ran"
