#!/usr/bin/env bash
# Builds the Debian packages with CPack into build/package/ (or $1):
#   merge-studio      /usr/bin/merge-studio, /usr/libexec/merge-studio/merge-studio-sumo-worker
#                     (a build with SUMO; depends on sumo), /usr/share/merge-studio/{assets,scenarios}, docs
#   merge-studio-dev  the static libraries, public headers and CMake package (MergeStudio::*)
# The code is built portable (-DMERGE_STUDIO_NATIVE=OFF): a package must run on any amd64
# machine, not only on CPUs like the build machine's. Prints each package's control fields.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/setup.sh
build=${1:-build/package}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
  -DMERGE_STUDIO_NATIVE=OFF -DMERGE_STUDIO_BUILD_TESTS=OFF -DMERGE_STUDIO_BUILD_BENCH=OFF
cmake --build "$build" -j2
rm -f "$build"/*.deb
(cd "$build" && cpack -G DEB)
for deb in "$build"/*.deb; do
  echo "== $deb"
  dpkg-deb --field "$deb" Package Version Architecture Depends Suggests
done
