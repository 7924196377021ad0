// Zone bounds from a predictor of your own. The planner takes, for every other vehicle, its four
// zone bounds at every time step (Obstacle::at_step); predict_constant_speed is only the paper's
// default. Here the vehicle ahead is also predicted to brake from 80 to 60 km/h at 1 m/s^2, with
// zones that widen by 1 m per second of horizon for the prediction's growing uncertainty.
#include <cstdio>

#include "merge/dmdp.hpp"

using namespace merge::dmdp;

namespace {

// [m] position after t_s seconds of braking at decel_mps2 from v0_mps down to v_end_mps.
double braking_position(double l0_m, double v0_mps, double v_end_mps, double decel_mps2,
                        double t_s) {
  const double t_brake_s = (v0_mps - v_end_mps) / decel_mps2;
  const double t = t_s < t_brake_s ? t_s : t_brake_s;
  const double l = l0_m + v0_mps * t - 0.5 * decel_mps2 * t * t;
  return l + v_end_mps * (t_s - t);
}

Obstacle braking_prediction(double l0_m, double v0_mps, const LatticeParams& params) {
  Obstacle o;
  for (int k = 0; k <= params.horizon_steps; ++k) {
    const double t_s = k * params.dt_s;
    const double p = braking_position(l0_m, v0_mps, 16.7, 1.0, t_s);
    const double grow_m = 1.0 * t_s;
    o.at_step.push_back({p - 35 - grow_m, p - 15 - grow_m, p + 15 + grow_m, p + 35 + grow_m});
  }
  return o;
}

// The planner's guarantee: a feasible plan keeps out of every prohibited zone it was given.
bool clear_of_zones(const PlanResult& r, const Problem& problem) {
  for (std::size_t k = 0; k < r.trajectory.size(); ++k)
    for (const Obstacle& o : problem.obstacles) {
      const double l_m = r.trajectory[k].l_m;
      if (l_m >= problem.zones_from_m && in_prohibited_zone(o.at_step[k], l_m)) return false;
    }
  return true;
}

}  // namespace

int main() {
  LatticeParams params;
  params.thinning.cell_m = 0.5;
  params.threads = 2;
  Problem problem;
  problem.ego = {0.0, 22.0, 0.0};
  problem.speed_limit = SpeedLimit::constant(27.8);
  problem.zones_from_m = 100;
  const Obstacle predictions[] = {
      predict_constant_speed(40, 22.2, {-35, -15, 15, 35}, params.dt_s, params.horizon_steps),
      braking_prediction(40, 22.2, params)};
  const char* names[] = {"constant speed", "braking"};
  Planner planner;
  for (int i = 0; i < 2; ++i) {
    problem.obstacles = {predictions[i]};
    const PlanResult r = planner.plan(problem, params);
    if (!r.status.ok()) {
      std::fprintf(stderr, "refused: %s\n", r.status.message.c_str());
      return 2;
    }
    if (!r.feasible() || !clear_of_zones(r, problem)) {
      std::printf("%-15s no plan clear of the predicted zones (%s)\n", names[i],
                  to_string(r.feasibility));
      return 1;
    }
    const TrajectoryPoint& end = r.trajectory.back();
    const ZoneBounds& z = predictions[i].at_step.back();
    std::printf("%-15s first jerk %+.1f m/s^3; at t = %.0f s: l = %.1f m, v = %.2f m/s, "
                "%.1f m behind the rear prohibited bound\n",
                names[i], r.jerk_mps3.front(), end.t_s, end.l_m, end.v_mps, z.pr_m - end.l_m);
  }
  return 0;
}
