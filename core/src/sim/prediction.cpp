#include "merge/sim/prediction.hpp"

#include <algorithm>

#include "merge/scenario/zones.hpp"

namespace merge::sim {

namespace {

// [m] distance covered in tau from speed v with acceleration a (< 0: braking) until the speed
// reaches `v_end`, then at v_end.
double travel(double v, double a, double v_end, double tau) {
  if (a == 0.0) return v * tau;
  const double t_end = std::max(0.0, (v_end - v) / a);
  if (tau <= t_end) return v * tau + 0.5 * a * tau * tau;
  return v * t_end + 0.5 * a * t_end * t_end + v_end * (tau - t_end);
}

}  // namespace

double PredictedVehicle::lo_m(double tau) const {
  if (!bounded) return l_m + v_mps * tau;
  const double t = std::min(tau, frozen_after_s);
  return l_m + travel(v_mps, -decel_mps2, 0.0, t) + v_mps * (tau - t);
}

double PredictedVehicle::hi_m(double tau) const {
  if (!bounded) return l_m + v_mps * tau;
  const double t = std::min(tau, frozen_after_s);
  return l_m + travel(v_mps, accel_mps2, std::max(v_cap_mps, v_mps), t) + v_mps * (tau - t);
}

std::vector<PredictedVehicle> measured(const scenario::Scenario& s,
                                       const std::vector<VehicleSample>& vehicles) {
  std::vector<PredictedVehicle> out;
  out.reserve(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    PredictedVehicle p;
    p.l_m = vehicles[i].l_m;
    p.v_mps = vehicles[i].v_mps;
    p.length_m = s.vehicles[i].length_m;
    p.offsets = scenario::zone_offsets(s.vehicles[i].zones, p.v_mps, p.length_m, s.ego.length_m);
    out.push_back(p);
  }
  return out;
}

std::vector<PredictedVehicle> predict(const scenario::Scenario& s,
                                      const std::vector<VehicleSample>& vehicles) {
  std::vector<PredictedVehicle> out = measured(s, vehicles);
  // The planner's prohibited zones always contain the overlap of the bodies (a collision): the
  // ego's front within (p - vehicle length, p + ego length).
  for (PredictedVehicle& p : out) {
    dmdp::ZoneOffsets& o = p.offsets;
    o.pr_m = std::min(o.pr_m, -p.length_m - 0.1);
    o.pf_m = std::max(o.pf_m, s.ego.length_m + 0.1);
    o.cr_m = std::min(o.cr_m, o.pr_m);
    o.cf_m = std::max(o.cf_m, o.pf_m);
  }
  const auto& pr = s.planner.prediction;
  if (pr.kind != scenario::PredictionKind::kBoundedAcceleration) return out;
  const auto& lat = s.planner.lattice;
  for (PredictedVehicle& p : out) {
    p.bounded = true;
    p.accel_mps2 = pr.accel_mps2;
    p.decel_mps2 = pr.decel_mps2;
    p.v_cap_mps = lat.v_cap_mps;
    p.frozen_after_s = lat.dt_s * lat.horizon_steps;
  }
  return out;
}

}  // namespace merge::sim
