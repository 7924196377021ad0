#!/bin/sh
# The DMDP planner, the IDM baseline and SUMO's own driver in SUMO traffic (docs/sumo.md,
# "Three planners in SUMO traffic"): scenarios/sumo_merge.json over SEEDS seeds at 800, 1600 and
# 2400 veh/h, one batch process a flow, side by side. Writes OUT/sumo-table-<flow>.csv (every
# run) and OUT/sumo-table.md (one row per planner and flow), and prints the table.
# Usage: scripts/sumo-table.sh [OUT] [SEEDS]   (OUT: out/, SEEDS: 100; MERGE_STUDIO: the program)
set -eu
out=${1:-out}
seeds=${2:-100}
program=${MERGE_STUDIO:-build/release/merge-studio}
mkdir -p "$out"
pids=""
for flow in 800 1600 2400; do
  "$program" batch scenarios/sumo_merge.json --planner dmdp,idm,sumo \
    --set traffic.flow_vph=$flow --set traffic.seed="$(seq -s, 1 "$seeds")" \
    --out "$out/sumo-table-$flow.csv" --summary "$out/sumo-table-$flow.md" \
    2> "$out/sumo-table-$flow.log" &
  pids="$pids $!"
done
status=0
for pid in $pids; do wait "$pid" || status=1; done  # 1: some run failed; the tables are written
head -n 2 "$out/sumo-table-800.md" > "$out/sumo-table.md"
for flow in 800 1600 2400; do tail -n +3 "$out/sumo-table-$flow.md" >> "$out/sumo-table.md"; done
cat "$out/sumo-table.md"
exit $status
