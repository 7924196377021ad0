#include "merge/sim/problem_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "merge/sim/behaviour.hpp"

namespace merge::sim {
namespace {

// [m] the widening of a zone for the motion between lattice times (docs/simulation.md): the
// ego leaves the chord of two lattice positions by at most a_max dt^2 / 8, and no zone of
// relative width W may be jumped over in one step: the relative travel per step is at most
// max(v, v_cap - v) dt (v_cap dt for a bounded prediction).
double zone_margin(const dmdp::LatticeParams& lat, const PredictedVehicle& p) {
  const double chord = lat.a_max_mps2 * lat.dt_s * lat.dt_s / 8.0 + 0.01;
  const double v_rel = p.bounded ? lat.v_cap_mps : std::max(p.v_mps, lat.v_cap_mps - p.v_mps);
  const double width = p.offsets.pf_m - p.offsets.pr_m;
  return std::max(chord, 0.5 * (v_rel * lat.dt_s - width) + 0.01);
}

// The first time in [t0, t1] where the zone front hi(t) + pf reaches x (hi is nondecreasing),
// or +inf if it does not.
double first_reach(const PredictedVehicle& p, double pf, double x, double t0, double t1) {
  if (p.hi_m(t0) + pf >= x) return t0;
  if (p.hi_m(t1) + pf < x) return std::numeric_limits<double>::infinity();
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (t0 + t1);
    (p.hi_m(m) + pf >= x ? t1 : t0) = m;
  }
  return t1;
}

// The zones of one vehicle at steps 0..n_t, widened; while not merged, a zone that covers the
// merge start at some time of step (k-1, k] also covers the stretch beyond it that an ego
// crossing into the section then could have reached by t_k (zones act only at l >= merge start,
// so that crossing is not checked where it happens).
dmdp::Obstacle widened_obstacle(const scenario::Scenario& s, const EgoKinematics& ego,
                                const PredictedVehicle& p, bool merged) {
  const auto& lat = s.planner.lattice;
  const dmdp::ZoneOffsets& o = p.offsets;
  const double m = zone_margin(lat, p), ms = s.road.merge_start_m;
  dmdp::Obstacle ob;
  ob.at_step.resize(static_cast<std::size_t>(lat.horizon_steps) + 1);
  for (int k = 0; k <= lat.horizon_steps; ++k) {
    const double tk = lat.dt_s * k;
    const double lo = p.lo_m(tk), hi = p.hi_m(tk);
    dmdp::ZoneBounds z{lo + o.cr_m, lo + o.pr_m - m, hi + o.pf_m + m, hi + o.cf_m};
    if (k >= 1 && !merged) {
      const double t_first = first_reach(p, o.pf_m + m, ms, tk - lat.dt_s, tk);
      const bool rear_before = p.lo_m(t_first < tk ? t_first : tk) + o.pr_m - m <= ms;
      if (t_first <= tk && rear_before) {
        const double vmax = std::min(lat.v_cap_mps, ego.v_mps + lat.a_max_mps2 * tk);
        z.pr_m = std::min(z.pr_m, ms);
        z.pf_m = std::max(z.pf_m, ms + vmax * (tk - t_first) + 0.01);
      }
    }
    z.cr_m = std::min(z.cr_m, z.pr_m);
    z.cf_m = std::max(z.cf_m, z.pf_m);
    ob.at_step[static_cast<std::size_t>(k)] = z;
  }
  return ob;
}

// The lane end as a wall: a standing prohibited zone from lane_end_m on (no caution zone, so
// it changes no reward), at every step.
dmdp::Obstacle lane_end_wall(const scenario::Scenario& s) {
  const double end = s.road.lane_end_m, far = end + 1e5;
  dmdp::Obstacle ob;
  ob.at_step.assign(static_cast<std::size_t>(s.planner.lattice.horizon_steps) + 1,
                    dmdp::ZoneBounds{end, end, far, far});
  return ob;
}

// The ramp's limit before the section and, from the merge start on, the lower of it and the
// target lane's: the ego may merge anywhere in the section, and merging must not leave it above
// the limit it then has.
dmdp::SpeedLimit section_limit(const scenario::Scenario& s) {
  const double ms = s.road.merge_start_m, lane = s.road.target_lane_speed_limit_mps;
  const dmdp::SpeedLimit& ramp = s.speed_limit;
  std::vector<double> xs{ms};
  for (const auto& p : ramp.points) xs.push_back(p.l_m);
  // Where a segment of the ramp's profile beyond ms crosses the target lane's limit.
  for (std::size_t i = 0; i + 1 < ramp.points.size(); ++i) {
    const auto& a = ramp.points[i];
    const auto& b = ramp.points[i + 1];
    if ((a.v_mps - lane) * (b.v_mps - lane) < 0)
      xs.push_back(a.l_m + (lane - a.v_mps) * (b.l_m - a.l_m) / (b.v_mps - a.v_mps));
  }
  std::sort(xs.begin(), xs.end());
  dmdp::SpeedLimit out;
  const double before = ms - 0.01;  // the step down at ms, over 1 cm
  auto add = [&out](double l, double v) {
    if (out.points.empty() || l > out.points.back().l_m) out.points.push_back({l, v});
  };
  for (const double x : xs) {
    if (x < before) {
      add(x, ramp.at(x));
    } else if (x == ms) {
      add(before, ramp.at(before));
      add(ms, std::min(ramp.at(ms), lane));
    } else if (x > ms) {
      add(x, std::min(ramp.at(x), lane));
    }
  }
  return out;
}

dmdp::Problem base_problem(const scenario::Scenario& s, const EgoKinematics& ego, bool merged) {
  dmdp::Problem p;
  p.ego = {ego.a_mps2, ego.v_mps, ego.l_m};
  p.speed_limit = merged ? dmdp::SpeedLimit::constant(s.road.target_lane_speed_limit_mps)
                         : s.speed_limit;
  p.zones_from_m = merged ? -std::numeric_limits<double>::infinity() : s.road.merge_start_m;
  return p;
}

}  // namespace

double continuation_horizon_s(const scenario::Scenario& s, double t_s) {
  const auto& lat = s.planner.lattice;
  return std::max(0.0, s.sim.duration_s - t_s - lat.dt_s * lat.horizon_steps);
}

dmdp::Problem make_relaxed_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                                   const std::vector<PredictedVehicle>& vehicles, bool merged) {
  dmdp::Problem p = base_problem(s, ego, merged);
  if (!merged) p.speed_limit = section_limit(s);
  for (const PredictedVehicle& v : vehicles) p.obstacles.push_back(widened_obstacle(s, ego, v, merged));
  if (!merged) p.obstacles.push_back(lane_end_wall(s));
  return p;
}

dmdp::Problem make_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                           const std::vector<PredictedVehicle>& vehicles, bool merged, double t_s) {
  dmdp::Problem p = make_relaxed_problem(s, ego, vehicles, merged);
  p.terminal = terminal_set(s, ego.l_m, vehicles, merged, continuation_horizon_s(s, t_s));
  return p;
}

dmdp::Problem make_paper_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                                 const std::vector<PredictedVehicle>& vehicles, bool merged) {
  dmdp::Problem p = base_problem(s, ego, merged);
  p.zones_from_m = s.road.merge_start_m;
  const auto& lat = s.planner.lattice;
  for (const PredictedVehicle& v : vehicles)
    p.obstacles.push_back(dmdp::predict_constant_speed(v.l_m, v.v_mps, v.offsets, lat.dt_s,
                                                       lat.horizon_steps));
  return p;
}

dmdp::Problem initial_problem(const scenario::Scenario& s) {
  const EgoKinematics ego{s.ego.a_mps2, s.ego.v_mps, s.ego.l_m};
  std::vector<VehicleSample> at0;
  for (const auto& v : s.vehicles) {
    const MotionState st = VehicleMotion(v).at(0.0);
    at0.push_back({st.l_m, st.v_mps, st.a_mps2});
  }
  if (s.planner.model == scenario::PlannerModel::kPaper)
    return make_paper_problem(s, ego, measured(s, at0), false);
  return make_problem(s, ego, predict(s, at0), false, 0.0);
}

}  // namespace merge::sim
