#pragma once
// A summary per planner over many runs (a seed sweep): `batch --summary FILE`.
#include <string>
#include <vector>

#include "cli/summary.hpp"

namespace merge::cli {

/// One Markdown row per planner and combination of the sweep values other than `except_key`'s
/// (the runs differing only in that key, e.g. traffic.seed, are pooled): runs, merged, runs with
/// a collision (of which the ego ran into the other), lane-end stops, runs that did not run
/// (the world failed), the smallest and the median of the runs' min TTC after the merge, the mean
/// merge time and the mean RMS jerk.
std::string planner_summary_markdown(const std::vector<SummaryRow>& rows,
                                     const std::string& except_key);

}  // namespace merge::cli
