// One DMDP plan: the ego on the ramp at 22 m/s, a vehicle 50 m ahead in the target lane at
// 80 km/h, a speed limit rising from 80 to 100 km/h. Prints the first jerk and where the plan ends.
#include <cstdio>

#include "merge/dmdp.hpp"

int main() {
  using namespace merge::dmdp;
  LatticeParams params;                  // dt 0.5 s, dj 0.5 m/s^3, j_max 2, a_max 2, v_cap 35,
  params.thinning.cell_m = 0.5;          // 20 steps, gamma 0.95; 0.5 m position cells
  params.threads = 2;

  Problem problem;
  problem.ego = {0.0, 22.0, 0.0};        // a [m/s^2], v [m/s], l [m]: the lattice is anchored here
  problem.speed_limit = SpeedLimit{{{0, 22.2}, {200, 27.8}}};  // v_max(l) points [m, m/s]
  problem.zones_from_m = 200;            // zones act beside the target lane only
  problem.obstacles.push_back(predict_constant_speed(50, 22.2, {-35, -15, 15, 35},
                                                     params.dt_s, params.horizon_steps));

  Planner planner;                       // keeps its threads and buffers between plans
  const PlanResult r = planner.plan(problem, params);
  if (!r.status.ok()) {                  // refused: the message names the value and the rule
    std::fprintf(stderr, "refused: %s\n", r.status.message.c_str());
    return 2;
  }
  if (!r.feasible()) {                   // no safe sequence: the caller must brake
    std::printf("no safe plan: %s\n", to_string(r.feasibility));
    return 1;
  }
  const TrajectoryPoint& end = r.trajectory.back();
  std::printf("feasible: V = %.4f, first jerk %+.1f m/s^3, %lld states\n", r.value,
              r.jerk_mps3.front(), static_cast<long long>(r.stats.states));
  std::printf("at t = %.1f s: l = %.1f m, v = %.2f m/s, a = %.2f m/s^2\n", end.t_s, end.l_m,
              end.v_mps, end.a_mps2);
  return 0;
}
