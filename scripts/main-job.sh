#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's two scenarios headlessly.
# Writes into out/ (or $1): one plan per scenario (JSON), the closed-loop runs of both planners
# (JSON), the metrics table, and the figures with a report (PNG + Markdown), all without a display.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
out=${1:-out}
scripts/setup.sh
build=${MERGE_BUILD_DIR:-build/release}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j2 --target merge-studio
ms="$build/merge-studio"
mkdir -p "$out"
for s in paper_scenario1 paper_scenario2; do
  "$ms" plan "scenarios/$s.json" > "$out/$s.plan.json"
  for p in dmdp idm; do
    "$ms" simulate "scenarios/$s.json" --planner "$p" --out "$out/$s.$p.run.json"
  done
done
"$ms" compare scenarios/paper_scenario1.json scenarios/paper_scenario2.json | tee "$out/compare.md"
env -u DISPLAY "$ms" render scenarios/paper_scenario1.json scenarios/paper_scenario2.json --out "$out/figures"
out_abs=$(cd "$out" && pwd)
echo
echo "main job: outputs in $out_abs"
echo "  plans:    $out/*.plan.json"
echo "  runs:     $out/*.run.json"
echo "  metrics:  $out/compare.md"
echo "  figures:  $out/figures/ (PNG, report.md)"
