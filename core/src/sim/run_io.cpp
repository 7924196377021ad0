#include "merge/sim/run_io.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "merge/scenario/scenario_io.hpp"

namespace merge::sim {

using nlohmann::json;

json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

namespace {
std::string cell(double x) {
  if (!std::isfinite(x)) return "";
  std::ostringstream os;
  os.precision(12);
  os << x;
  return os.str();
}
}  // namespace

json safety_to_json(const SafetyMeasures& q) {
  return {{"unsafe", q.unsafe},
          {"prohibited_steps_before_merge", q.prohibited_steps_before_merge},
          {"prohibited_steps_after_merge", q.prohibited_steps_after_merge},
          {"collision", q.collision},
          {"collision_id", q.collision_id},
          {"ego_at_fault", q.ego_at_fault},
          {"collision_t_s", num(q.collision_t_s)},
          {"min_ttc_s", num(q.min_ttc_s)},
          {"min_rss_margin_front_m", num(q.min_rss_margin_front_m)},
          {"min_rss_margin_rear_m", num(q.min_rss_margin_rear_m)},
          {"max_drac_mps2", num(q.max_drac_mps2)},
          {"caution_time_s", q.caution_time_s}};
}

json metrics_to_json(const Metrics& m) {
  return {{"merged", m.merged},
          {"lane_end_violation", m.lane_end_violation},
          {"merge_time_s", num(m.merge_time_s)},
          {"merge_position_m", num(m.merge_position_m)},
          {"front_id", m.front.id},
          {"front_gap_m", num(m.front.m)},
          {"front_gap_s", num(m.front.s)},
          {"rear_id", m.rear.id},
          {"rear_gap_m", num(m.rear.m)},
          {"rear_gap_s", num(m.rear.s)},
          {"gap_ratio", num(m.gap_ratio)},
          {"min_gap_m", num(m.min_gap_m)},
          {"entered_prohibited", m.entered_prohibited},
          {"prohibited_steps", m.prohibited_steps},
          {"first_prohibited_t_s", num(m.first_prohibited_t_s)},
          {"safety", safety_to_json(m.safety)},
          {"max_abs_accel_mps2", m.max_abs_accel_mps2},
          {"max_abs_jerk_mps3", m.max_abs_jerk_mps3},
          {"rms_jerk_mps3", m.rms_jerk_mps3},
          {"mean_abs_speed_error_mps", m.mean_abs_speed_error_mps},
          {"max_speed_excess_mps", m.max_speed_excess_mps},
          {"plans", m.plan_time.count},
          {"plan_ms_min", m.plan_time.min_ms},
          {"plan_ms_avg", m.plan_time.avg_ms},
          {"plan_ms_max", m.plan_time.max_ms},
          {"plan_ms_p99", m.plan_time.p99_ms},
          {"states_avg", m.states_avg},
          {"states_max", m.states_max},
          {"fallbacks", m.fallbacks},
          {"relaxed_steps", m.relaxed_steps},
          {"backup_steps", m.backup_steps},
          {"nominal_steps", m.nominal_steps},
          {"unverified_steps", m.unverified_steps},
          {"braking_steps", m.braking_steps},
          {"sim_time_s", m.sim_time_s},
          {"end_reason", m.end_reason}};
}

json run_to_json(const Run& run, const scenario::Scenario& s, const Metrics& m) {
  json j;
  j["scenario"] = s.name;
  j["planner"] = to_string(run.planner);
  j["end_reason"] = to_string(run.end);
  j["error"] = run.error;
  j["merge"] = {{"merged", run.merge.merged}, {"violation", run.merge.violation}, {"step", run.merge.step},
                {"t_s", run.merge.t_s}, {"l_m", run.merge.l_m}};
  j["metrics"] = metrics_to_json(m);
  j["vehicles"] = json::array();
  for (const auto& v : run_vehicles(run, s))
    j["vehicles"].push_back({{"id", v.id}, {"label", v.label}, {"length_m", v.length_m}});
  json steps = json::array();
  for (const StepRecord& r : run.steps) {
    json vs = json::array();
    for (const auto& v : r.vehicles) vs.push_back({{"l_m", v.l_m}, {"v_mps", v.v_mps}});
    steps.push_back({{"t_s", r.t_s}, {"a_mps2", r.a_mps2}, {"v_mps", r.v_mps}, {"l_m", r.l_m},
                     {"j_mps3", r.j_mps3}, {"v_max_mps", r.v_max_mps}, {"merged", r.merged},
                     {"in_prohibited", r.in_prohibited}, {"in_caution", r.in_caution},
                     {"collision_with", r.collision_with}, {"planned", r.planned},
                     {"feasible", r.feasible}, {"decision", to_string(r.decision)},
                     {"plan_ms", r.plan_ms},
                     {"states", r.states}, {"vehicles", vs}});
  }
  j["steps"] = std::move(steps);
  return j;
}

std::string run_to_csv(const Run& run, const scenario::Scenario& s) {
  std::ostringstream os;
  os << "t_s,a_mps2,v_mps,l_m,j_mps3,v_max_mps,merged,in_prohibited,in_caution,feasible,plan_ms,states";
  for (const auto& v : run_vehicles(run, s)) os << ',' << v.id << "_l_m," << v.id << "_v_mps";
  os << '\n';
  for (const StepRecord& r : run.steps) {
    os << cell(r.t_s) << ',' << cell(r.a_mps2) << ',' << cell(r.v_mps) << ',' << cell(r.l_m) << ','
       << cell(r.j_mps3) << ',' << cell(r.v_max_mps) << ',' << (r.merged ? 1 : 0) << ','
       << (r.in_prohibited ? 1 : 0) << ',' << (r.in_caution ? 1 : 0) << ',' << (r.feasible ? 1 : 0)
       << ',' << cell(r.plan_ms) << ',' << r.states;
    for (const auto& v : r.vehicles) os << ',' << cell(v.l_m) << ',' << cell(v.v_mps);
    os << '\n';
  }
  return os.str();
}

namespace {

// The member `key` of the object at `at`, of the kind `is` checks; else a ScenarioError.
const json& member(const json& j, const std::string& at, const char* key, bool (json::*is)() const,
                   const char* kind, const std::string& file) {
  if (!j.is_object()) throw scenario::ScenarioError(file, at, "must be an object");
  const auto it = j.find(key);
  if (it == j.end()) throw scenario::ScenarioError(file, at, std::string("missing \"") + key + "\"");
  if (!((*it).*is)())
    throw scenario::ScenarioError(file, at + "/" + key, std::string("must be ") + kind);
  return *it;
}

// A recorded sample value: a number, or null for an absent vehicle.
double sample_value(const json& v, const std::string& at, const char* key, const std::string& file) {
  const auto it = v.is_object() ? v.find(key) : v.end();
  if (it == v.end()) throw scenario::ScenarioError(file, at, std::string("missing \"") + key + "\"");
  if (it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!it->is_number()) throw scenario::ScenarioError(file, at + "/" + key, "must be a number or null");
  return it->get<double>();
}

scenario::Vehicle recorded_vehicle(const json& v, const std::string& at, const scenario::Scenario& s,
                                   const std::string& file) {
  const std::string id = member(v, at, "id", &json::is_string, "a string", file).get<std::string>();
  for (const scenario::Vehicle& listed : s.vehicles)
    if (listed.id == id) return listed;
  scenario::Vehicle d;
  if (!s.vehicles.empty()) d.zones = s.vehicles.front().zones;
  d.id = id;
  d.label = member(v, at, "label", &json::is_string, "a string", file).get<std::string>();
  d.length_m = member(v, at, "length_m", &json::is_number, "a number", file).get<double>();
  return d;
}

}  // namespace

Run recorded_traffic_from_json(const json& j, const scenario::Scenario& s, const std::string& file) {
  Run run;
  run.scenario_name = member(j, "", "scenario", &json::is_string, "a string", file).get<std::string>();
  const json& vehicles = member(j, "", "vehicles", &json::is_array, "an array", file);
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    run.vehicles.push_back(recorded_vehicle(vehicles[i], "/vehicles/" + std::to_string(i), s, file));
  const json& steps = member(j, "", "steps", &json::is_array, "an array", file);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::string at = "/steps/" + std::to_string(k);
    StepRecord r;
    r.t_s = member(steps[k], at, "t_s", &json::is_number, "a number", file).get<double>();
    const json& vs = member(steps[k], at, "vehicles", &json::is_array, "an array", file);
    if (vs.size() != run.vehicles.size())
      throw scenario::ScenarioError(file, at + "/vehicles",
                                    "has " + std::to_string(vs.size()) + " samples, the file has " +
                                        std::to_string(run.vehicles.size()) + " vehicles");
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const std::string vat = at + "/vehicles/" + std::to_string(i);
      const double l = sample_value(vs[i], vat, "l_m", file);
      const double v = sample_value(vs[i], vat, "v_mps", file);
      r.vehicles.push_back(std::isfinite(l) && std::isfinite(v) ? VehicleSample{l, v, 0.0}
                                                                : absent_sample());
    }
    run.steps.push_back(std::move(r));
  }
  return run;
}

}  // namespace merge::sim
