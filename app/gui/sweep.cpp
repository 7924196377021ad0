// The background sweep (sweep.hpp).
#include "sweep.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "field_labels.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/study/planner_pair.hpp"

namespace merge::gui {

std::vector<double> sweep_values(const SweepSpec& spec) {
  const int n = std::clamp(spec.count, 2, kMaxSweepPoints);
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(spec.from + (spec.to - spec.from) * i / (n - 1));
  return v;
}

namespace {

// The scenario of `j` (a scenario's JSON) with `value` at `pointer`.
scenario::Scenario variant_of_json(nlohmann::json j, const std::string& pointer, double value) {
  const nlohmann::json::json_pointer p(pointer);
  const bool integer = j.contains(p) && j[p].is_number_integer();
  if (integer) j[p] = static_cast<std::int64_t>(std::llround(value));
  else j[p] = value;
  return scenario::scenario_from_json(j, "sweep");
}

bool accepted(const nlohmann::json& base, const std::string& pointer, double value) {
  try {
    variant_of_json(base, pointer, value);
    return true;
  } catch (const scenario::ScenarioError&) {
    return false;
  }
}

// `end` if the scenario accepts it, else the accepted value nearest to it between `value` (which
// the scenario has) and `end`, by bisection.
double nearest_accepted(const nlohmann::json& base, const std::string& pointer, double value,
                        double end) {
  if (accepted(base, pointer, end)) return end;
  double good = value, bad = end;
  while (std::abs(bad - good) > 1e-6 * std::abs(end - value)) {
    const double mid = 0.5 * (good + bad);
    (accepted(base, pointer, mid) ? good : bad) = mid;
  }
  return good;
}

}  // namespace

scenario::Scenario sweep_variant(const scenario::Scenario& base, const std::string& pointer,
                                 double value) {
  return variant_of_json(scenario::scenario_to_json(base), pointer, value);
}

SweepRange proposed_range(const scenario::Scenario& base, const std::string& pointer) {
  const nlohmann::json j = scenario::scenario_to_json(base);
  const double v = j[nlohmann::json::json_pointer(pointer)].get<double>();
  const double lo = v == 0 ? -1.0 : v - 0.5 * std::abs(v);
  const double hi = v == 0 ? 1.0 : v + 0.5 * std::abs(v);
  return {nearest_accepted(j, pointer, v, lo), nearest_accepted(j, pointer, v, hi)};
}

SweepRange rounded_inward(SweepRange r, double factor) {
  const double width = r.to - r.from;
  if (!(width > 0) || !(factor > 0)) return r;
  for (int decimals = 0; decimals <= 3; ++decimals) {
    const double scale = std::pow(10.0, decimals) * factor;  // rounding steps per file unit
    // Inward, and never past the end itself (the division back may land a ulp outside it).
    const double from = std::max(r.from, std::ceil(r.from * scale - 1e-9) / scale);
    const double to = std::min(r.to, std::floor(r.to * scale + 1e-9) / scale);
    if (to - from >= 0.9 * width) return {from, to};
  }
  return r;
}

bool is_variant_of(const scenario::Scenario& s, const scenario::Scenario& base,
                   const std::string& pointer) {
  nlohmann::json js = scenario::scenario_to_json(s);
  const nlohmann::json jb = scenario::scenario_to_json(base);
  const nlohmann::json::json_pointer p(pointer);
  if (jb.contains(p) && js.contains(p)) js[p] = jb[p];
  return js == jb;
}

SweepPoint sweep_point_of(double value, const sim::Metrics& m) {
  SweepPoint pt;
  pt.value = value;
  pt.merged = m.merged;
  pt.unsafe = m.safety.unsafe;
  pt.merge_time_s = m.merge_time_s;
  pt.min_gap_m = m.min_gap_m;
  pt.rms_jerk_mps3 = m.rms_jerk_mps3;
  pt.min_ttc_s = m.safety.min_ttc_s;
  return pt;
}

namespace {

// One variant's DMDP closed loop, planned with `planner` and `ahead` (kept from point to point: no
// warm-up).
SweepPoint run_variant(const scenario::Scenario& base, const SweepSpec& spec, double value,
                       dmdp::Planner& planner, sim::PlanAhead& ahead) {
  SweepPoint pt;
  pt.value = value;
  try {
    const scenario::Scenario s = sweep_variant(base, spec.pointer, value);
    sim::SimOptions o;
    o.dmdp_planner = &planner;
    o.plan_ahead = &ahead;
    const sim::Run run = study::run_planner(s, study::planner_of(s), o);
    pt = sweep_point_of(value, sim::compute_metrics(run, s));
    if (!run.error.empty()) pt.error = run.error;
  } catch (const scenario::ScenarioError& e) {  // named as the editor names it
    pt.error = on_screen_error(field_of_error(base, e), spec.speeds_in_kmh);
  } catch (const std::exception& e) {
    pt.error = e.what();
  }
  return pt;
}

}  // namespace

SweepJob::SweepJob(scenario::Scenario base, SweepSpec spec)
    : base_(std::move(base)), spec_(std::move(spec)), thread_([this] { run(); }) {}

SweepJob::~SweepJob() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

std::vector<SweepPoint> SweepJob::points() const {
  std::lock_guard<std::mutex> lock(mu_);
  return points_;
}

void SweepJob::run() {
  dmdp::Planner planner;
  sim::PlanAhead ahead;
  for (double v : sweep_values(spec_)) {
    if (cancel_.load()) break;
    SweepPoint pt = run_variant(base_, spec_, v, planner, ahead);
    std::lock_guard<std::mutex> lock(mu_);
    points_.push_back(std::move(pt));
  }
  done_.store(true);
}

}  // namespace merge::gui
