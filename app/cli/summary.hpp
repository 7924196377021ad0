#pragma once
// The metrics table shared by `compare` and `batch`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merge/sim/metrics.hpp"

namespace merge::cli {

/// One row of a summary: the run's identity and its metrics.
struct SummaryRow {
  std::string file, scenario, planner, overrides;
  sim::Metrics metrics;
};

/// A row whose metrics are sim::metrics_to_json's object, as batch parts store them.
struct JsonSummaryRow {
  std::string file, scenario, planner, overrides;
  nlohmann::json metrics;
};
JsonSummaryRow to_json_row(const SummaryRow& row);

/// Whether a summary file `out` is JSON (.json) rather than CSV (.csv, or "" for stdout); a
/// UsageError for any other name.
bool summary_out_is_json(const std::string& out);

/// A compact Markdown table: one row a run, the metrics of docs/simulation.md as columns.
std::string markdown_table(const std::vector<SummaryRow>& rows);
/// Every metric (metrics_to_json keys) as CSV columns after file, scenario, planner, overrides.
std::string csv_table(const std::vector<SummaryRow>& rows);
/// A JSON array of {file, scenario, planner, overrides, metrics}.
std::string json_table(const std::vector<SummaryRow>& rows);
/// The same tables from rows with JSON metrics (identical text for the same metrics).
std::string csv_table(const std::vector<JsonSummaryRow>& rows);
std::string json_table(const std::vector<JsonSummaryRow>& rows);

}  // namespace merge::cli
