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
}  // namespace

std::string markdown_table(const std::vector<SummaryRow>& rows) {
  std::ostringstream os;
  os << "| scenario | planner | merged | merge t [s] | merge l [m] | front gap [m / s] | "
        "rear gap [m / s] | front/rear | min gap [m] | prohibited zone | max abs a [m/s^2] | "
        "max abs j [m/s^3] | RMS j [m/s^3] | mean abs(v - v_max) [m/s] | plan ms min / avg / max / p99 | "
        "states/plan | fallbacks |\n";
  os << "|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : rows) {
    const sim::Metrics& m = r.metrics;
    std::string merged = m.merged ? (m.merged_at_lane_end ? "at lane end" : "yes")
                                  : (m.lane_end_violation ? "violation" : "no (" + m.end_reason + ")");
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
       << (r.planner == "dmdp" ? fixed(m.states_avg, 0) : std::string("-")) << " | "
       << m.fallbacks << " |\n";
  }
  return os.str();
}

std::string csv_table(const std::vector<SummaryRow>& rows) {
  std::ostringstream os;
  const nlohmann::json keys = sim::metrics_to_json(sim::Metrics{});
  os << "file,scenario,planner,overrides";
  for (auto it = keys.begin(); it != keys.end(); ++it) os << ',' << it.key();
  os << '\n';
  for (const auto& r : rows) {
    os << csv_escape(r.file) << ',' << csv_escape(r.scenario) << ',' << r.planner << ','
       << csv_escape(r.overrides);
    const nlohmann::json j = sim::metrics_to_json(r.metrics);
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

std::string json_table(const std::vector<SummaryRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"file", r.file}, {"scenario", r.scenario}, {"planner", r.planner},
                 {"overrides", r.overrides}, {"metrics", sim::metrics_to_json(r.metrics)}});
  return a.dump(2) + "\n";
}

}  // namespace merge::cli
