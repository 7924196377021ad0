#!/usr/bin/env bash
# Builds the libFuzzer target (clang, ASan, UBSan) in build/fuzz and runs it for N seconds
# (default 60) in one process a core (MERGE_FUZZ_WORKERS, default nproc; their logs
# build/fuzz/fuzz-*.log), seeded from scenarios/ and tests/data/bad/, sharing build/fuzz/corpus.
# A crash is copied to tests/data/fuzz/ (tests/hardening/fuzz_regression_test.cpp loads every
# file there) and the script exits non-zero. Usage: scripts/fuzz.sh [SECONDS] [libFuzzer flags...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-60}
shift || true
build=build/fuzz
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DMERGE_STUDIO_FUZZ=ON -DMERGE_STUDIO_BUILD_APP=OFF \
  -DMERGE_STUDIO_BUILD_TESTS=OFF -DMERGE_STUDIO_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j2 --target fuzz_scenario
mkdir -p "$build/corpus" "$build/crashes" tests/data/fuzz
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
status=0
workers=${MERGE_FUZZ_WORKERS:-$(nproc)}
rm -f "$build"/fuzz-*.log
# -jobs/-workers: libFuzzer runs that many processes, each for the whole time, each writing its
# log to fuzz-JOB.log in the current folder (hence the subshell in build/fuzz), which it prints
# when the process ends. -rss_limit_mb: a plan is refused over its budget (32 MiB here), so
# 1.5 GB means a real leak.
(cd "$build" && ./fuzz_scenario corpus "$root/scenarios" "$root/tests/data/bad" \
  "$root/tests/data/fuzz" -jobs="$workers" -workers="$workers" \
  -max_total_time="$seconds" -max_len=16384 -timeout=20 -rss_limit_mb=1536 \
  -artifact_prefix="$root/$build/crashes/" -print_final_stats=1 "$@") || status=$?
found=0
for f in "$build"/crashes/*; do
  [ -e "$f" ] || continue
  cp "$f" "tests/data/fuzz/$(basename "$f")"
  echo "fuzz: new finding tests/data/fuzz/$(basename "$f") (add it to git; the test loads it)"
  rm "$f"
  found=1
done
if [ "$status" -ne 0 ] || [ "$found" -ne 0 ]; then
  echo "fuzz: FAILED (status $status)" >&2
  exit 1
fi
echo "fuzz: no crash in ${seconds} s on $workers processes"
