#include "merge/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "merge/sim/rss.hpp"

namespace merge::sim {

TimingStats timing_stats(std::vector<double> ms) {
  TimingStats t;
  t.count = static_cast<int>(ms.size());
  if (ms.empty()) return t;
  std::sort(ms.begin(), ms.end());
  t.min_ms = ms.front();
  t.max_ms = ms.back();
  double sum = 0;
  for (double x : ms) sum += x;
  t.avg_ms = sum / static_cast<double>(ms.size());
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(ms.size())));
  t.p99_ms = ms[std::max<std::size_t>(rank, 1) - 1];
  return t;
}

namespace {

double min_nan(double a, double b) { return std::isnan(a) || b < a ? b : a; }
double max_nan(double a, double b) { return std::isnan(a) || b > a ? b : a; }

// The nearest vehicle whose front is ahead of l_m (front) and at or behind it (rear), or -1.
void neighbours(const StepRecord& r, int& front, int& rear) {
  front = rear = -1;
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const double p = r.vehicles[i].l_m;
    if (!std::isfinite(p)) continue;  // not on the road at this step
    if (p > r.l_m) {
      if (front < 0 || p < r.vehicles[static_cast<std::size_t>(front)].l_m) front = static_cast<int>(i);
    } else if (rear < 0 || p > r.vehicles[static_cast<std::size_t>(rear)].l_m) {
      rear = static_cast<int>(i);
    }
  }
}

void merge_gaps(const Run& run, const scenario::Scenario& s, Metrics& m) {
  const std::vector<scenario::Vehicle>& vs = run_vehicles(run, s);
  const StepRecord& r = run.steps[static_cast<std::size_t>(run.merge.step)];
  m.merge_time_s = r.t_s;
  m.merge_position_m = r.l_m;
  int fi, ri;
  neighbours(r, fi, ri);
  if (fi >= 0) {
    const auto i = static_cast<std::size_t>(fi);
    m.front.id = vs[i].id;
    m.front.m = r.vehicles[i].l_m - vs[i].length_m - r.l_m;
    m.front.s = r.v_mps > 0 ? m.front.m / r.v_mps : std::numeric_limits<double>::infinity();
  }
  if (ri >= 0) {
    const auto i = static_cast<std::size_t>(ri);
    m.rear.id = vs[i].id;
    m.rear.m = r.l_m - s.ego.length_m - r.vehicles[i].l_m;
    m.rear.s = r.vehicles[i].v_mps > 0 ? m.rear.m / r.vehicles[i].v_mps
                                       : std::numeric_limits<double>::infinity();
  }
  if (fi >= 0 && ri >= 0) m.gap_ratio = m.front.m / m.rear.m;
}

// TTC, RSS margins and DRAC of one step after the merge.
void after_merge_step(const StepRecord& r, const scenario::Scenario& s,
                      const std::vector<scenario::Vehicle>& vs, SafetyMeasures& q) {
  int fi, ri;
  neighbours(r, fi, ri);
  if (fi >= 0) {
    const auto i = static_cast<std::size_t>(fi);
    const double gap = r.vehicles[i].l_m - vs[i].length_m - r.l_m;
    const double closing = r.v_mps - r.vehicles[i].v_mps;
    if (closing > 0 && gap > 0) q.min_ttc_s = min_nan(q.min_ttc_s, gap / closing);
    q.min_rss_margin_front_m = min_nan(
        q.min_rss_margin_front_m, gap - rss_safe_distance_m(s.merge_rule.rss, r.v_mps, r.vehicles[i].v_mps));
  }
  if (ri >= 0) {
    const auto i = static_cast<std::size_t>(ri);
    const double gap = r.l_m - s.ego.length_m - r.vehicles[i].l_m;
    const double closing = r.vehicles[i].v_mps - r.v_mps;
    if (closing > 0 && gap > 0) {
      q.min_ttc_s = min_nan(q.min_ttc_s, gap / closing);
      q.max_drac_mps2 = max_nan(q.max_drac_mps2, closing * closing / (2.0 * gap));
    }
    q.min_rss_margin_rear_m = min_nan(
        q.min_rss_margin_rear_m, gap - rss_safe_distance_m(s.merge_rule.rss, r.vehicles[i].v_mps, r.v_mps));
  }
}

void safety_measures(const Run& run, const scenario::Scenario& s, Metrics& m) {
  SafetyMeasures& q = m.safety;
  const std::vector<scenario::Vehicle>& vs = run_vehicles(run, s);
  const double T = s.planner.control_period_s;
  for (const StepRecord& r : run.steps) {
    if (r.in_prohibited) ++(r.merged ? q.prohibited_steps_after_merge : q.prohibited_steps_before_merge);
    if (r.in_caution) q.caution_time_s += T;
    if (r.merged) after_merge_step(r, s, vs, q);
    if (r.collision_with >= 0 && !q.collision) {
      const auto i = static_cast<std::size_t>(r.collision_with);
      q.collision = true;
      q.collision_id = vs[i].id;
      q.collision_t_s = r.t_s;
      q.ego_at_fault = r.vehicles[i].l_m > r.l_m;  // the vehicle's front is ahead: the ego hit its rear
    }
  }
  q.unsafe = q.prohibited_steps_before_merge > 0 || m.lane_end_violation || q.collision;
}

}  // namespace

Metrics compute_metrics(const Run& run, const scenario::Scenario& s) {
  Metrics m;
  m.merged = run.merge.merged;
  m.lane_end_violation = run.merge.violation;
  m.fallbacks = run.fallbacks;
  m.relaxed_steps = run.relaxed_steps;
  m.backup_steps = run.backup_steps;
  m.nominal_steps = run.nominal_steps;
  m.unverified_steps = run.unverified_steps;
  m.braking_steps = run.braking_steps;
  m.end_reason = to_string(run.end);
  if (run.steps.empty()) return m;
  m.sim_time_s = run.steps.back().t_s;
  if (run.merge.merged && run.merge.step >= 0) merge_gaps(run, s, m);

  const std::vector<scenario::Vehicle>& vs = run_vehicles(run, s);
  double jsum = 0, verr = 0;
  int periods = 0;
  std::vector<double> ms;
  double states_sum = 0;
  for (const StepRecord& r : run.steps) {
    m.max_abs_accel_mps2 = std::max(m.max_abs_accel_mps2, std::abs(r.a_mps2));
    verr += std::abs(r.v_mps - r.v_max_mps);
    m.max_speed_excess_mps = std::max(m.max_speed_excess_mps, r.v_mps - r.v_max_mps);
    if (r.planned) {
      m.max_abs_jerk_mps3 = std::max(m.max_abs_jerk_mps3, std::abs(r.j_mps3));
      jsum += r.j_mps3 * r.j_mps3;
      ++periods;
      ms.push_back(r.plan_ms);
      states_sum += static_cast<double>(r.states);
      m.states_max = std::max(m.states_max, r.states);
    }
    if (r.in_prohibited) {
      if (!m.entered_prohibited) m.first_prohibited_t_s = r.t_s;
      m.entered_prohibited = true;
      ++m.prohibited_steps;
    }
    if (r.l_m >= s.road.merge_start_m) {
      for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
        const double p = r.vehicles[i].l_m;
        if (!std::isfinite(p)) continue;
        const double g = p > r.l_m ? p - vs[i].length_m - r.l_m : r.l_m - s.ego.length_m - p;
        m.min_gap_m = min_nan(m.min_gap_m, g);
      }
    }
  }
  safety_measures(run, s, m);
  m.mean_abs_speed_error_mps = verr / static_cast<double>(run.steps.size());
  if (periods > 0) {
    m.rms_jerk_mps3 = std::sqrt(jsum / periods);
    m.states_avg = states_sum / periods;
  }
  m.plan_time = timing_stats(std::move(ms));
  return m;
}

}  // namespace merge::sim
