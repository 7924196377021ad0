#include "merge/sim/committed_plan.hpp"

#include <algorithm>
#include <cmath>

#include "merge/sim/merge_rule.hpp"

namespace merge::sim {
namespace {

// The jerk of the motion at time t (within the period ending at t1), and until when it holds.
double jerk_at(const CommittedMotion& c, const EgoKinematics& x, double t, double t1, double T,
               const dmdp::LatticeParams& lat, double* until) {
  const double t0 = static_cast<double>(c.k0) * T;
  const auto n = static_cast<long>(c.jerk_mps3.size());
  const long idx = static_cast<long>(std::floor((t - t0) / lat.dt_s + 1e-9));
  if (idx < n) {
    *until = std::min(t1, t0 + static_cast<double>(idx + 1) * lat.dt_s);
    return c.jerk_mps3[static_cast<std::size_t>(idx)];
  }
  *until = t1;
  const double h = t1 - t;
  if (c.continuation.kind == Continuation::Kind::kSpeed)
    return speed_change_jerk(x, c.continuation.target_mps, c.continuation.accel_mps2,
                             lat.j_max_mps3, h);
  return std::clamp(-x.a_mps2 / h, -lat.j_max_mps3, lat.j_max_mps3);
}

}  // namespace

EgoKinematics motion_step(const CommittedMotion& c, EgoKinematics x, long k, double T,
                          const dmdp::LatticeParams& lat, double* first_jerk) {
  const double t1 = static_cast<double>(k + 1) * T;
  double t = static_cast<double>(k) * T;
  const double schedule_end = static_cast<double>(c.k0) * T +
                              static_cast<double>(c.jerk_mps3.size()) * lat.dt_s;
  bool first = true;
  for (int guard = 0; guard < 64 && t < t1 - 1e-12; ++guard) {
    double until = t1;
    const double j = jerk_at(c, x, t, t1, T, lat, &until);
    if (first && first_jerk) *first_jerk = j;
    first = false;
    if (until <= t + 1e-12) until = t1;
    x = integrate_jerk(x, j, until - t);
    // In the continuation, land exactly on a = 0 (settled, or stopped) and on the target speed.
    if (until > schedule_end - 1e-9) {
      if (std::abs(x.a_mps2) < 1e-9) x.a_mps2 = 0.0;
      const Continuation& cont = c.continuation;
      if (cont.kind == Continuation::Kind::kSpeed && x.a_mps2 == 0.0 &&
          std::abs(x.v_mps - cont.target_mps) < 1e-9)
        x.v_mps = cont.target_mps;
    }
    t = until;
  }
  return x;
}

Verification verify(const scenario::Scenario& s, const CommittedMotion& c, long k,
                    EgoKinematics x, bool merged, const std::vector<PredictedVehicle>& predicted,
                    long k_end) {
  // 1 um more on each side of the prohibited zones, against rounding between the prediction and
  // the later measurement of the same motion.
  std::vector<PredictedVehicle> pred = predicted;
  for (PredictedVehicle& p : pred) {
    p.offsets.pr_m -= 1e-6;
    p.offsets.pf_m += 1e-6;
  }
  const double T = s.planner.control_period_s, ms = s.road.merge_start_m;
  const auto& lat = s.planner.lattice;
  Verification v{true, -1, 0};
  const auto fail = [&v](long i) {
    if (v.ok) v = {false, i, 0};
    ++v.failing_steps;
  };
  for (long i = k; i <= k_end; ++i) {
    const double tau = static_cast<double>(i - k) * T;
    if (!merged) {
      if (x.l_m >= s.road.lane_end_m) {
        fail(i);
        v.failing_steps += k_end - i;  // the run would end here
        v.lane_end = true;
        return v;
      }
      merged = merge_allowed(s, x.l_m, x.v_mps, pred, tau);
    }
    if ((merged || x.l_m >= ms) && worst_relation(pred, tau, x.l_m) == ZoneRelation::kProhibited)
      fail(i);
    if (i < k_end) x = motion_step(c, x, i, T, lat);
  }
  return v;
}

}  // namespace merge::sim
