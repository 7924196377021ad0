#include "merge/sim/simulator.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "merge/scenario/zones.hpp"
#include "merge/sim/idm_planner.hpp"

namespace merge::sim {

const char* to_string(PlannerKind k) { return k == PlannerKind::kDmdp ? "dmdp" : "idm"; }

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::kDuration: return "duration";
    case EndReason::kAfterMerge: return "after_merge";
    case EndReason::kStandstill: return "standstill";
    case EndReason::kLaneEnd: return "lane_end_violation";
    case EndReason::kPlannerError: return "planner_error";
  }
  return "?";
}

EgoKinematics integrate_jerk(const EgoKinematics& s, double j, double T) {
  const double v0 = std::max(0.0, s.v_mps), a = s.a_mps2;
  auto v_at = [&](double t) { return v0 + a * t + 0.5 * j * t * t; };
  auto l_at = [&](double t) { return s.l_m + v0 * t + 0.5 * a * t * t + j * t * t * t / 6.0; };
  // Does the speed become negative within (0, T]? Its minimum is at an end or at t* = -a/j (j > 0).
  bool stops = v_at(T) < 0;
  if (!stops && j > 0 && a < 0) {
    const double ts = -a / j;
    if (ts > 0 && ts < T && v_at(ts) < 0) stops = true;
  }
  if (!stops) {
    // The exact discretisation of the triple integrator: x' = Phi(T) x + Gamma(T) j, x = (l, v, a).
    Eigen::Matrix3d phi;
    phi << 1.0, T, 0.5 * T * T,  //
        0.0, 1.0, T,             //
        0.0, 0.0, 1.0;
    const Eigen::Vector3d gamma(T * T * T / 6.0, 0.5 * T * T, T);
    const Eigen::Vector3d x = phi * Eigen::Vector3d(s.l_m, v0, a) + gamma * j;
    return {x(2), std::max(0.0, x(1)), x(0)};
  }
  // The first root of v0 + a t + j t^2 / 2 in [0, T].
  double tau;
  if (std::abs(j) < 1e-12) {
    tau = a < 0 ? v0 / -a : 0.0;
  } else {
    const double disc = std::max(0.0, a * a - 2.0 * j * v0);
    const double r1 = (-a - std::sqrt(disc)) / j, r2 = (-a + std::sqrt(disc)) / j;
    const double lo = std::min(r1, r2), hi = std::max(r1, r2);
    tau = lo >= 0 ? lo : hi;
  }
  tau = std::clamp(tau, 0.0, T);
  return {0.0, 0.0, l_at(tau)};
}

double fallback_jerk(double a_mps2, double j_max, double a_max, double T) {
  return std::clamp((-a_max - a_mps2) / T, -j_max, j_max);
}

ZoneRelation zone_relation(const dmdp::ZoneBounds& z, double l_m) {
  if (l_m >= z.pr_m && l_m <= z.pf_m) return ZoneRelation::kProhibited;
  if (l_m >= z.cr_m && l_m <= z.cf_m) return ZoneRelation::kCaution;
  return ZoneRelation::kFree;
}

std::vector<dmdp::ZoneBounds> real_zones(const scenario::Scenario& s,
                                         const std::vector<VehicleSample>& vehicles) {
  std::vector<dmdp::ZoneBounds> z;
  z.reserve(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    z.push_back(scenario::zone_bounds(s.vehicles[i].zones, vehicles[i].l_m, vehicles[i].v_mps,
                                      s.vehicles[i].length_m, s.ego.length_m));
  return z;
}

dmdp::Problem make_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                           const std::vector<VehicleSample>& vehicles, bool merged) {
  dmdp::Problem p;
  p.ego = {ego.a_mps2, ego.v_mps, ego.l_m};
  p.speed_limit = merged ? dmdp::SpeedLimit::constant(s.road.target_lane_speed_limit_mps)
                         : s.speed_limit;
  p.zones_from_m = s.road.merge_start_m;
  const auto& lat = s.planner.lattice;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const dmdp::ZoneOffsets o = scenario::zone_offsets(s.vehicles[i].zones, vehicles[i].v_mps,
                                                       s.vehicles[i].length_m, s.ego.length_m);
    p.obstacles.push_back(dmdp::predict_constant_speed(vehicles[i].l_m, vehicles[i].v_mps, o,
                                                       lat.dt_s, lat.horizon_steps));
  }
  return p;
}

Run simulate(const scenario::Scenario& s, const SimOptions& options) {
  Run run;
  run.scenario_name = s.name;
  run.planner = options.planner;
  const double T = s.planner.control_period_s;
  const auto& lat = s.planner.lattice;
  std::vector<VehicleMotion> motions;
  for (const auto& v : s.vehicles) motions.emplace_back(v);
  dmdp::Planner planner;
  EgoKinematics ego{s.ego.a_mps2, s.ego.v_mps, s.ego.l_m};
  if (options.planner == PlannerKind::kDmdp) {
    // Warm-up, not timed and not used: the planner allocates and touches its buffers once, as a
    // vehicle's planner does at start-up, so the first control period is not charged with the
    // page faults of fresh memory (0.1-0.2 s for the ~40 MB of the reference grid on this VM).
    std::vector<VehicleSample> at_start;
    for (const auto& m : motions) {
      const MotionState st = m.at(0.0);
      at_start.push_back({st.l_m, st.v_mps, st.a_mps2});
    }
    planner.plan(make_problem(s, ego, at_start, false), lat);
  }
  bool merged = false;
  double standstill_since = -1;
  const long max_steps = static_cast<long>(std::ceil(s.sim.duration_s / T - 1e-9));

  for (long k = 0;; ++k) {
    StepRecord r;
    r.t_s = static_cast<double>(k) * T;
    r.a_mps2 = ego.a_mps2;
    r.v_mps = ego.v_mps;
    r.l_m = ego.l_m;
    for (const auto& m : motions) {
      const MotionState st = m.at(r.t_s);
      r.vehicles.push_back({st.l_m, st.v_mps, st.a_mps2});
    }
    const auto zones = real_zones(s, r.vehicles);
    bool any_prohibited = false, all_free = true;
    for (const auto& z : zones) {
      const ZoneRelation rel = zone_relation(z, ego.l_m);
      any_prohibited = any_prohibited || rel == ZoneRelation::kProhibited;
      all_free = all_free && rel == ZoneRelation::kFree;
    }
    if (ego.l_m >= s.road.merge_start_m) {
      r.in_prohibited = any_prohibited;
      r.in_caution = !any_prohibited && !all_free;
    }

    // The merge rule (docs/simulation.md).
    bool end = false;
    if (!merged) {
      bool now = false;
      if (ego.l_m >= s.road.lane_end_m) {
        if (!any_prohibited) {
          now = true;
          run.merge.at_lane_end = true;
        } else {
          run.merge.violation = true;
          run.merge.step = static_cast<int>(run.steps.size());
          run.merge.t_s = r.t_s;
          run.merge.l_m = ego.l_m;
          run.end = EndReason::kLaneEnd;
          end = true;
        }
      } else if (ego.l_m >= s.road.merge_start_m) {
        now = all_free || (ego.l_m >= s.road.merge_by_m && !any_prohibited);
      }
      if (now) {
        merged = true;
        run.merge.merged = true;
        run.merge.step = static_cast<int>(run.steps.size());
        run.merge.t_s = r.t_s;
        run.merge.l_m = ego.l_m;
      }
    }
    r.merged = merged;
    r.v_max_mps = merged ? s.road.target_lane_speed_limit_mps : s.speed_limit.at(ego.l_m);

    // The stop rules.
    if (!end) {
      if (k >= max_steps) {
        run.end = EndReason::kDuration;
        end = true;
      } else if (merged && r.t_s - run.merge.t_s >= s.sim.after_merge_s - 1e-9) {
        run.end = EndReason::kAfterMerge;
        end = true;
      } else if (!merged && ego.v_mps < 0.1) {
        if (standstill_since < 0) standstill_since = r.t_s;
        if (s.sim.standstill_stop_s > 0 && r.t_s - standstill_since >= s.sim.standstill_stop_s - 1e-9) {
          run.end = EndReason::kStandstill;
          end = true;
        }
      } else {
        standstill_since = -1;
      }
    }
    if (end) {
      run.steps.push_back(std::move(r));
      break;
    }

    // Decide and execute one period.
    r.planned = true;
    EgoKinematics next;
    if (options.planner == PlannerKind::kDmdp) {
      const dmdp::Problem problem = make_problem(s, ego, r.vehicles, merged);
      const dmdp::PlanResult res = planner.plan(problem, lat);
      r.plan_ms = res.stats.total_ms;
      r.states = res.stats.states;
      if (!res.status.ok()) {
        run.end = EndReason::kPlannerError;
        run.error = res.status.message;
        r.planned = false;
        run.steps.push_back(std::move(r));
        break;
      }
      double j;
      if (res.feasible() && !res.jerk_mps3.empty()) {
        j = res.jerk_mps3.front();
      } else {
        r.feasible = false;
        ++run.fallbacks;
        if (run.first_fallback_t_s < 0) run.first_fallback_t_s = r.t_s;
        j = fallback_jerk(ego.a_mps2, lat.j_max_mps3, lat.a_max_mps2, T);
      }
      r.j_mps3 = j;
      if (options.on_plan) options.on_plan(r, res);
      next = integrate_jerk(ego, j, T);
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<MeasuredVehicle> mv;
      mv.reserve(r.vehicles.size());
      for (std::size_t i = 0; i < r.vehicles.size(); ++i)
        mv.push_back({r.vehicles[i].l_m, r.vehicles[i].v_mps, s.vehicles[i].length_m});
      const IdmDecision d =
          idm_decide(s.idm, ego.l_m, ego.v_mps, r.v_max_mps, mv, merged, s.road.lane_end_m);
      const auto t1 = std::chrono::steady_clock::now();
      r.plan_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
      r.j_mps3 = (d.a_mps2 - ego.a_mps2) / T;
      next = integrate_jerk({d.a_mps2, ego.v_mps, ego.l_m}, 0.0, T);
      if (next.v_mps > 0 || d.a_mps2 > 0) next.a_mps2 = d.a_mps2;
    }
    run.steps.push_back(std::move(r));
    ego = next;
  }
  return run;
}

}  // namespace merge::sim
