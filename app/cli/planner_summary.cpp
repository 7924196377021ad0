#include "cli/planner_summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "cli/common.hpp"

namespace merge::cli {

namespace {

// The overrides text ("k1=v1 k2=v2") without the term of `key`.
std::string without_key(const std::string& overrides, const std::string& key) {
  std::istringstream in(overrides);
  std::string out;
  for (std::string term; in >> term;)
    if (term.rfind(key + "=", 0) != 0) out += (out.empty() ? "" : " ") + term;
  return out;
}

struct Pool {
  int runs = 0, merged = 0, collisions = 0, at_fault = 0, lane_end = 0, errors = 0;
  std::vector<double> ttc_s, merge_s, rms_jerk;
};

double mean(const std::vector<double>& x) {
  if (x.empty()) return NAN;
  double s = 0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

void add(Pool& p, const sim::Metrics& m) {
  ++p.runs;
  if (m.end_reason == "world_error" || m.end_reason == "planner_error") {
    ++p.errors;
    return;
  }
  p.merged += m.merged;
  p.collisions += m.safety.collision;
  p.at_fault += m.safety.collision && m.safety.ego_at_fault;
  p.lane_end += m.lane_end_violation;
  if (std::isfinite(m.safety.min_ttc_s)) p.ttc_s.push_back(m.safety.min_ttc_s);
  if (m.merged) p.merge_s.push_back(m.merge_time_s);
  p.rms_jerk.push_back(m.rms_jerk_mps3);
}

std::string percent(int k, int n) { return n ? fixed(100.0 * k / n, 1) + " %" : "-"; }

}  // namespace

std::string planner_summary_markdown(const std::vector<SummaryRow>& rows,
                                     const std::string& except_key) {
  std::vector<std::pair<std::string, std::string>> order;  // (sweep values, planner), first seen
  std::map<std::pair<std::string, std::string>, Pool> pools;
  for (const SummaryRow& r : rows) {
    const auto key = std::make_pair(without_key(r.overrides, except_key), r.planner);
    if (!pools.count(key)) order.push_back(key);
    add(pools[key], r.metrics);
  }
  std::ostringstream os;
  os << "| runs of | planner | runs | merged | collisions (ego ran into it) | lane-end stops | "
        "did not run | min TTC after merge, smallest / median [s] | merge time, mean [s] | "
        "RMS jerk, mean [m/s^3] |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& key : order) {
    const Pool& p = pools[key];
    const int ran = p.runs - p.errors;
    const double smallest =
        p.ttc_s.empty() ? NAN : *std::min_element(p.ttc_s.begin(), p.ttc_s.end());
    os << "| " << (key.first.empty() ? "-" : key.first) << " | " << key.second << " | " << p.runs
       << " | " << percent(p.merged, ran) << " | " << p.collisions << " (" << p.at_fault << ") | "
       << p.lane_end << " | " << p.errors << " | " << fixed(smallest, 2) << " / "
       << fixed(median(p.ttc_s), 2) << " | " << fixed(mean(p.merge_s), 1) << " | "
       << fixed(mean(p.rms_jerk), 2) << " |\n";
  }
  return os.str();
}

}  // namespace merge::cli
