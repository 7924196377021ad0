#!/usr/bin/env bash
# ctest Install.InstalledProgramRunsSumoWithItsInstalledWorker (a build with SUMO): installs the
# build tree into a temporary prefix and checks that the SUMO worker is installed in
# libexec/merge-studio, and that the installed merge-studio, run from a folder outside both trees
# with no MERGE_STUDIO_SUMO_WORKER, finds that installed worker (a wrapper put in its place
# records that it ran) and simulates 5 s of a SUMO scenario.
# Usage: installed_sumo_worker.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/merge-install-sumo.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
unset MERGE_STUDIO_SUMO_WORKER

prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" --component app > "$work/install.log"
ms=$prefix/bin/merge-studio
worker=$prefix/libexec/merge-studio/merge-studio-sumo-worker
[ -x "$worker" ] || fail "not installed: libexec/merge-studio/merge-studio-sumo-worker"
[ ! -e "$prefix/bin/merge-studio-sumo-worker" ] || fail "the worker must not be installed in bin/"

mv "$worker" "$worker.real"
printf '#!/bin/sh\ntouch "%s"\nexec "%s" "$@"\n' "$work/worker-ran" "$worker.real" > "$worker"
chmod +x "$worker"

mkdir "$work/run" && cd "$work/run"
XDG_CACHE_HOME=$work/cache "$ms" simulate "$prefix/share/merge-studio/scenarios/sumo_merge.json" \
  --set sim.duration_s=5 --out run.json > simulate.log 2>&1 ||
  { cat simulate.log; fail "the installed program could not simulate a SUMO scenario"; }
[ -e "$work/worker-ran" ] || fail "the installed program did not run the installed worker"
grep -q '"end_reason": *"duration"' run.json || { head -c 600 run.json; fail "the run did not last its 5 s"; }
grep -q '"label": *"sumo"' run.json || fail "the run shows no vehicle of SUMO's flows"
echo "installed SUMO worker: in libexec/merge-studio, found and run by the installed program"
