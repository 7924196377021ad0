#pragma once
// merge-studio bench --plan-ahead: whole closed loops timed planning every step in turn and
// planning ahead (merge/sim/plan_ahead.hpp), in the same invocation (docs/performance.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario.hpp"

namespace merge::cli {

/// Each scenario on each grid ("R1", "R0"; `threads` threads a plan in turn): an untimed run
/// each way, then `rounds` rounds of one run in turn and one planning ahead, timed whole. Prints
/// a Markdown table (median loop times, speed-up, how the plans ahead were used) and returns its
/// figures; `same` is false where the two runs differ in any step (they must not).
nlohmann::json bench_plan_ahead(const std::vector<scenario::Scenario>& scenarios,
                                const std::vector<std::string>& grids, int threads, int rounds);

}  // namespace merge::cli
