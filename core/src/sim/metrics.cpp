#include "merge/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

Metrics compute_metrics(const Run& run, const scenario::Scenario& s) {
  Metrics m;
  m.merged = run.merge.merged;
  m.merged_at_lane_end = run.merge.merged && run.merge.at_lane_end;
  m.lane_end_violation = run.merge.violation;
  m.fallbacks = run.fallbacks;
  m.end_reason = to_string(run.end);
  if (run.steps.empty()) return m;
  m.sim_time_s = run.steps.back().t_s;
  const double Le = s.ego.length_m;

  if (run.merge.merged && run.merge.step >= 0) {
    const StepRecord& r = run.steps[static_cast<std::size_t>(run.merge.step)];
    m.merge_time_s = r.t_s;
    m.merge_position_m = r.l_m;
    int fi = -1, ri = -1;
    for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
      const double p = r.vehicles[i].l_m;
      if (p > r.l_m) {
        if (fi < 0 || p < r.vehicles[static_cast<std::size_t>(fi)].l_m) fi = static_cast<int>(i);
      } else if (ri < 0 || p > r.vehicles[static_cast<std::size_t>(ri)].l_m) {
        ri = static_cast<int>(i);
      }
    }
    if (fi >= 0) {
      const auto& v = r.vehicles[static_cast<std::size_t>(fi)];
      m.front.id = s.vehicles[static_cast<std::size_t>(fi)].id;
      m.front.m = v.l_m - s.vehicles[static_cast<std::size_t>(fi)].length_m - r.l_m;
      m.front.s = r.v_mps > 0 ? m.front.m / r.v_mps : std::numeric_limits<double>::infinity();
    }
    if (ri >= 0) {
      const auto& v = r.vehicles[static_cast<std::size_t>(ri)];
      m.rear.id = s.vehicles[static_cast<std::size_t>(ri)].id;
      m.rear.m = r.l_m - Le - v.l_m;
      m.rear.s = v.v_mps > 0 ? m.rear.m / v.v_mps : std::numeric_limits<double>::infinity();
    }
    if (fi >= 0 && ri >= 0) m.gap_ratio = m.front.m / m.rear.m;
  }

  double jsum = 0, verr = 0;
  int periods = 0;
  std::vector<double> ms;
  double states_sum = 0;
  for (const StepRecord& r : run.steps) {
    m.max_abs_accel_mps2 = std::max(m.max_abs_accel_mps2, std::abs(r.a_mps2));
    verr += std::abs(r.v_mps - r.v_max_mps);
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
        const double g = p > r.l_m ? p - s.vehicles[i].length_m - r.l_m : r.l_m - Le - p;
        if (std::isnan(m.min_gap_m) || g < m.min_gap_m) m.min_gap_m = g;
      }
    }
  }
  m.mean_abs_speed_error_mps = verr / static_cast<double>(run.steps.size());
  if (periods > 0) {
    m.rms_jerk_mps3 = std::sqrt(jsum / periods);
    m.states_avg = states_sum / periods;
  }
  m.plan_time = timing_stats(std::move(ms));
  return m;
}

}  // namespace merge::sim
