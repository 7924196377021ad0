#pragma once
// The metrics table shared by `compare` and `batch`.
#include <string>
#include <vector>

#include "merge/sim/metrics.hpp"

namespace merge::cli {

/// One row of a summary: the run's identity and its metrics.
struct SummaryRow {
  std::string file, scenario, planner, overrides;
  sim::Metrics metrics;
};

/// A compact Markdown table: one row a run, the metrics of docs/simulation.md as columns.
std::string markdown_table(const std::vector<SummaryRow>& rows);
/// Every metric (metrics_to_json keys) as CSV columns after file, scenario, planner, overrides.
std::string csv_table(const std::vector<SummaryRow>& rows);
/// A JSON array of {file, scenario, planner, overrides, metrics}.
std::string json_table(const std::vector<SummaryRow>& rows);

}  // namespace merge::cli
