#include "merge/sim/idm_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace merge::sim {

double idm_acceleration(const scenario::IdmParams& p, double v_mps, double v0_mps,
                        bool has_leader, double gap_m, double v_lead_mps) {
  double free_term;
  if (v0_mps > 0) free_term = std::pow(v_mps / v0_mps, p.delta);
  else free_term = v_mps > 0 ? std::numeric_limits<double>::infinity() : 1.0;
  double interaction = 0.0;
  if (has_leader) {
    const double dv = v_mps - v_lead_mps;
    const double s_star =
        p.min_gap_m + std::max(0.0, v_mps * p.time_gap_s +
                                        v_mps * dv / (2.0 * std::sqrt(p.max_accel_mps2 * p.comfort_decel_mps2)));
    const double s = std::max(gap_m, 1e-3);
    interaction = (s_star / s) * (s_star / s);
  }
  return p.max_accel_mps2 * (1.0 - free_term - interaction);
}

IdmDecision idm_decide(const scenario::IdmParams& p, double ego_l_m, double ego_v_mps,
                       double v_max_mps, const std::vector<MeasuredVehicle>& vehicles,
                       bool merged, double lane_end_m) {
  IdmDecision d;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    if (vehicles[i].l_m <= ego_l_m) continue;
    if (d.leader < 0 || vehicles[i].l_m < vehicles[static_cast<std::size_t>(d.leader)].l_m)
      d.leader = static_cast<int>(i);
  }
  double a;
  if (d.leader >= 0) {
    const MeasuredVehicle& L = vehicles[static_cast<std::size_t>(d.leader)];
    a = idm_acceleration(p, ego_v_mps, v_max_mps, true, L.l_m - L.length_m - ego_l_m, L.v_mps);
  } else {
    a = idm_acceleration(p, ego_v_mps, v_max_mps, false);
  }
  if (!merged) {
    const double a_end = idm_acceleration(p, ego_v_mps, v_max_mps, true, lane_end_m - ego_l_m, 0.0);
    if (a_end < a) {
      a = a_end;
      d.lane_end_limits = true;
    }
  }
  if (std::isnan(a)) a = -p.max_decel_mps2;
  d.a_mps2 = std::clamp(a, -p.max_decel_mps2, p.max_accel_mps2);
  return d;
}

}  // namespace merge::sim
