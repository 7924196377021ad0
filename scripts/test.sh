#!/usr/bin/env bash
# The test command: installs what is missing, builds (Release) and runs the whole suite through
# ctest. Exits non-zero on any failure. Usage: scripts/test.sh   (from anywhere in the repo)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup.sh
build=${MERGE_BUILD_DIR:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2
# Tests must not depend on a display: the figures and the offscreen GUI use OSMesa.
env -u DISPLAY ctest --test-dir "$build" --output-on-failure -j2
