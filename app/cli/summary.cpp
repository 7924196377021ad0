#include "cli/summary.hpp"

#include <sstream>

#include "cli/common.hpp"
#include "merge/sim/run_io.hpp"

namespace merge::cli {

namespace {
std::string gap(const sim::Gap& g) {
  if (g.id.empty()) return "-";
  return fixed(g.m, 1) + " / " + fixed(g.s, 2);
}
std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}
// The metrics with the nested safety measures as "safety.KEY" columns.
nlohmann::json flat_metrics(const nlohmann::json& j) {
  nlohmann::json out = nlohmann::json::object();
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_object()) {
      out[it.key()] = it.value();
      continue;
    }
    for (auto sub = it.value().begin(); sub != it.value().end(); ++sub)
      out[it.key() + "." + sub.key()] = sub.value();
  }
  return out;
}
std::vector<JsonSummaryRow> to_json_rows(const std::vector<SummaryRow>& rows) {
  std::vector<JsonSummaryRow> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(to_json_row(r));
  return out;
}
}  // namespace

std::string markdown_table(const std::vector<SummaryRow>& rows) {
  std::ostringstream os;
  os << "| scenario | planner | merged | merge t [s] | merge l [m] | front gap [m / s] | "
        "rear gap [m / s] | front/rear | min gap [m] | prohibited zone | max abs a [m/s^2] | "
        "max abs j [m/s^3] | RMS j [m/s^3] | mean abs(v - v_max) [m/s] | plan ms min / avg / max / p99 | "
        "states/plan | fallbacks | unsafe | collision | min TTC after merge [s] | "
        "min RSS margin front / rear [m] |\n";
  os << "|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|---|---:|---:|\n";
  for (const auto& r : rows) {
    const sim::Metrics& m = r.metrics;
    std::string merged = m.merged ? "yes"
                                  : (m.lane_end_violation ? "violation" : "no (" + m.end_reason + ")");
    const sim::SafetyMeasures& q = m.safety;
    const std::string collision =
        q.collision ? q.collision_id + (q.ego_at_fault ? " (ego ran into it)" : " (it ran into the ego)")
                    : "no";
    std::string prohibited = m.entered_prohibited
                                 ? "yes (" + std::to_string(m.prohibited_steps) + " steps from " +
                                       fixed(m.first_prohibited_t_s, 1) + " s)"
                                 : "no";
    os << "| " << r.scenario << (r.overrides.empty() ? "" : " [" + r.overrides + "]") << " | "
       << r.planner << " | " << merged << " | " << fixed(m.merge_time_s, 1) << " | "
       << fixed(m.merge_position_m, 1) << " | " << gap(m.front) << " | " << gap(m.rear) << " | "
       << fixed(m.gap_ratio, 2) << " | " << fixed(m.min_gap_m, 1) << " | " << prohibited << " | "
       << fixed(m.max_abs_accel_mps2, 2) << " | " << fixed(m.max_abs_jerk_mps3, 2) << " | "
       << fixed(m.rms_jerk_mps3, 2) << " | " << fixed(m.mean_abs_speed_error_mps, 2) << " | "
       << fixed(m.plan_time.min_ms, 2) << " / " << fixed(m.plan_time.avg_ms, 2) << " / "
       << fixed(m.plan_time.max_ms, 2) << " / " << fixed(m.plan_time.p99_ms, 2) << " | "
       << (r.planner.rfind("dmdp", 0) == 0 ? fixed(m.states_avg, 0) : std::string("-")) << " | "
       << m.fallbacks << " | " << (q.unsafe ? "**yes**" : "no") << " | " << collision << " | "
       << fixed(q.min_ttc_s, 2) << " | " << fixed(q.min_rss_margin_front_m, 1) << " / "
       << fixed(q.min_rss_margin_rear_m, 1) << " |\n";
  }
  return os.str();
}

bool summary_out_is_json(const std::string& out) {
  auto ends_with = [&](const std::string& tail) {
    return out.size() >= tail.size() && out.compare(out.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (out.empty() || ends_with(".csv")) return false;
  if (ends_with(".json")) return true;
  throw UsageError("--out must end in .csv or .json: " + out);
}

JsonSummaryRow to_json_row(const SummaryRow& r) {
  return {r.file, r.scenario, r.planner, r.overrides, sim::metrics_to_json(r.metrics)};
}

std::string csv_table(const std::vector<SummaryRow>& rows) { return csv_table(to_json_rows(rows)); }

std::string json_table(const std::vector<SummaryRow>& rows) {
  return json_table(to_json_rows(rows));
}

std::string csv_table(const std::vector<JsonSummaryRow>& rows) {
  std::ostringstream os;
  const nlohmann::json keys = flat_metrics(sim::metrics_to_json(sim::Metrics{}));
  os << "file,scenario,planner,overrides";
  for (auto it = keys.begin(); it != keys.end(); ++it) os << ',' << it.key();
  os << '\n';
  for (const auto& r : rows) {
    os << csv_escape(r.file) << ',' << csv_escape(r.scenario) << ',' << r.planner << ','
       << csv_escape(r.overrides);
    const nlohmann::json j = flat_metrics(r.metrics);
    for (auto it = keys.begin(); it != keys.end(); ++it) {
      const auto& v = j.at(it.key());
      os << ',';
      if (v.is_null()) continue;
      if (v.is_string()) os << csv_escape(v.get<std::string>());
      else if (v.is_boolean()) os << (v.get<bool>() ? 1 : 0);
      else os << v.dump();
    }
    os << '\n';
  }
  return os.str();
}

std::string json_table(const std::vector<JsonSummaryRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"file", r.file}, {"scenario", r.scenario}, {"planner", r.planner},
                 {"overrides", r.overrides}, {"metrics", r.metrics}});
  return a.dump(2) + "\n";
}

}  // namespace merge::cli
