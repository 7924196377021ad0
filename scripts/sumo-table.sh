#!/bin/sh
# The DMDP planner, the IDM baseline and SUMO's own driver in SUMO traffic (docs/sumo.md,
# "Three planners in SUMO traffic"): scenarios/sumo_merge.json over 100 seeds at 800, 1600 and
# 2400 veh/h. Writes OUT/sumo-table.csv (every run) and OUT/sumo-table.md (per planner and flow).
# Usage: scripts/sumo-table.sh [OUT] [SEEDS]   (OUT: out/, SEEDS: 100; MERGE_STUDIO: the program)
set -eu
out=${1:-out}
seeds=${2:-100}
program=${MERGE_STUDIO:-build/release/merge-studio}
mkdir -p "$out"
"$program" batch scenarios/sumo_merge.json --planner dmdp,idm,sumo \
  --set traffic.flow_vph=800,1600,2400 --set traffic.seed="$(seq -s, 1 "$seeds")" \
  --out "$out/sumo-table.csv" --summary "$out/sumo-table.md"
cat "$out/sumo-table.md"
