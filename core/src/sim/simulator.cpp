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

namespace {
/// Every vehicle's exact state at t_s (scenario order).
std::vector<VehicleSample> samples_at(const std::vector<VehicleMotion>& motions, double t_s) {
  std::vector<VehicleSample> out;
  out.reserve(motions.size());
  for (const auto& m : motions) {
    const MotionState st = m.at(t_s);
    out.push_back({st.l_m, st.v_mps, st.a_mps2});
  }
  return out;
}
}  // namespace

std::vector<VehicleSample> initial_samples(const scenario::Scenario& s) {
  std::vector<VehicleMotion> motions;
  for (const auto& v : s.vehicles) motions.emplace_back(v);
  return samples_at(motions, 0.0);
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

namespace {

// Margins of the planner's zones (docs/simulation.md, "Zones between lattice times").
// Between two lattice times the ego's position leaves the chord of its two lattice positions by
// at most a_max dt^2 / 8 (its second derivative is bounded by a_max); a constant-speed vehicle
// moves on its chord. A zone of relative width W cannot be jumped over in one step when the
// relative travel per step, at most max(v, v_cap - v) dt, is below W plus twice the margin.
double zone_margin(const dmdp::LatticeParams& lat, const dmdp::ZoneOffsets& o, double v_mps) {
  const double chord = lat.a_max_mps2 * lat.dt_s * lat.dt_s / 8.0 + 0.01;
  const double travel = std::max(v_mps, lat.v_cap_mps - v_mps) * lat.dt_s;
  return std::max(chord, 0.5 * (travel - (o.pf_m - o.pr_m)) + 0.01);
}

// What the ego's position changes by while its acceleration is brought to 0 at j_max (its speed
// moves monotonically to the settled speed): at most a_max^3 / (6 j_max^2) towards a zone.
double settle_margin(const dmdp::LatticeParams& lat) {
  return std::pow(lat.a_max_mps2, 3) / (6.0 * lat.j_max_mps3 * lat.j_max_mps3) + 0.01;
}

// [m] an upper bound of the distance to a stop from any state of settled speed u: settle first
// (at most a_max / j_max seconds at most u + a_max^2 / (2 j_max)), then the jerk-limited stop
// from (0, u): u^2/(2A) + uA/(2J) (trapezoid) or u sqrt(u/J) (triangle).
double stop_distance_bound(const dmdp::LatticeParams& lat, double u) {
  const double A = lat.a_max_mps2, J = lat.j_max_mps3;
  u = std::max(0.0, u);
  const double settle = (u + A * A / (2.0 * J)) * (A / J);
  const double brake = u >= A * A / J ? u * u / (2.0 * A) + u * A / (2.0 * J) : u * std::sqrt(u / J);
  return settle + brake;
}

constexpr double kSpeedTolerance = 0.25;  // [m/s] of the hold condition (lattice speeds are discrete)
constexpr double kNone = 1e6;             // [m/s] "no bound"

}  // namespace

std::vector<dmdp::TerminalBand> terminal_bands(const scenario::Scenario& s, double ego_l_m,
                                               const std::vector<VehicleSample>& vehicles) {
  const auto& lat = s.planner.lattice;
  const double Th = lat.dt_s * lat.horizon_steps, ms = s.road.merge_start_m;
  // The predicted prohibited zones at the end of the horizon, inflated as in make_problem.
  struct Z { double lo, hi, v; };
  std::vector<Z> zones;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const dmdp::ZoneOffsets o = scenario::zone_offsets(s.vehicles[i].zones, vehicles[i].v_mps,
                                                       s.vehicles[i].length_m, s.ego.length_m);
    const double m = zone_margin(lat, o, vehicles[i].v_mps) + settle_margin(lat);
    const double p = vehicles[i].l_m + vehicles[i].v_mps * Th;
    zones.push_back({p + o.pr_m - m, p + o.pf_m + m, vehicles[i].v_mps});
  }
  // Only the end positions the ego can reach matter (speeds in [0, v_cap]).
  const double L0 = ego_l_m - 1.0, L1 = ego_l_m + lat.v_cap_mps * Th + 5.0;
  // The stop staircase: an end state at l <= b[u] with settled speed <= u can stop before ms.
  const double cell = std::max(lat.thinning.cell_m, 0.0);
  std::vector<double> cuts{L0, L1, ms};
  std::vector<double> stair;  // stair[u]: b for settled speed u m/s
  for (int u = 0; u <= static_cast<int>(lat.v_cap_mps) + 2; ++u) {
    stair.push_back(ms - 0.5 - cell - stop_distance_bound(lat, u));
    cuts.push_back(stair.back());
  }
  for (const Z& z : zones) {
    cuts.push_back(z.lo);
    cuts.push_back(z.hi);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<dmdp::TerminalBand> bands;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const double x0 = cuts[c], x1 = cuts[c + 1];
    if (x1 <= L0 || x0 >= L1 || x1 - x0 < 1e-9) continue;
    const double xm = 0.5 * (x0 + x1);
    bool in_zone = false;
    double vlo = -kNone, vhi = kNone;
    for (const Z& z : zones) {
      if (xm >= z.lo && xm <= z.hi) in_zone = true;
      if (z.hi < xm) vlo = std::max(vlo, z.v - kSpeedTolerance);
      if (z.lo > xm) vhi = std::min(vhi, z.v + kSpeedTolerance);
    }
    if (in_zone && x0 >= ms) continue;  // prohibited by the zone itself
    // Stop option: the largest u whose staircase point is at or beyond x1.
    int u = -1;
    if (x1 <= ms)
      while (u + 1 < static_cast<int>(stair.size()) && stair[static_cast<std::size_t>(u + 1)] >= x1) ++u;
    if (u == static_cast<int>(stair.size()) - 1) continue;  // can stop from any speed
    const bool gap = !in_zone && vlo <= vhi;
    double lo = -kNone, hi = -kNone;  // the empty set by default: no settled speed is -1e6
    if (gap && u >= 0) {
      if (vlo <= u) {
        hi = std::max<double>(u, vhi);
      } else {
        lo = vlo;
        hi = vhi;
      }
    } else if (gap) {
      lo = vlo;
      hi = vhi;
    } else if (u >= 0) {
      hi = u;
    }
    if (!bands.empty() && bands.back().v_lo_mps == lo && bands.back().v_hi_mps == hi &&
        bands.back().l_hi_m == x0) {
      bands.back().l_hi_m = x1;
    } else {
      bands.push_back({x0, x1, lo, hi});
    }
  }
  return bands;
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
    dmdp::Obstacle ob = dmdp::predict_constant_speed(vehicles[i].l_m, vehicles[i].v_mps, o,
                                                     lat.dt_s, lat.horizon_steps);
    const double m = zone_margin(lat, o, vehicles[i].v_mps);
    const double ms = s.road.merge_start_m, vi = vehicles[i].v_mps;
    for (std::size_t k = 0; k < ob.at_step.size(); ++k) {
      dmdp::ZoneBounds& z = ob.at_step[k];
      const double mk = m + (static_cast<int>(k) == lat.horizon_steps ? settle_margin(lat) : 0.0);
      z.pr_m -= mk;
      z.pf_m += mk;
      // Entering the section between lattice times: zones act only at l >= merge_start, so a
      // step from before it to inside it is not checked where it crosses. If the (inflated) zone
      // covers merge_start at some time of the step (k-1, k], an ego that crossed there can be
      // at most vmax (t_k - t_first) beyond it at t_k: that stretch joins the zone at step k.
      if (k >= 1) {
        const double tk = lat.dt_s * static_cast<double>(k), tk1 = tk - lat.dt_s;
        const double p0 = vehicles[i].l_m;
        double lo = tk1, hi = tk;  // times of the step where the zone covers ms
        if (vi > 0) {
          lo = std::max(lo, (ms - (o.pf_m + m) - p0) / vi);
          hi = std::min(hi, (ms - (o.pr_m - m) - p0) / vi);
        } else if (!(p0 + o.pr_m - m <= ms && ms <= p0 + o.pf_m + m)) {
          lo = hi + 1.0;
        }
        if (lo <= hi) {
          const double vmax = std::min(lat.v_cap_mps, ego.v_mps + lat.a_max_mps2 * tk);
          z.pr_m = std::min(z.pr_m, ms);
          z.pf_m = std::max(z.pf_m, ms + vmax * (tk - lo) + 0.01);
        }
      }
      z.cr_m = std::min(z.cr_m, z.pr_m);
      z.cf_m = std::max(z.cf_m, z.pf_m);
    }
    p.obstacles.push_back(std::move(ob));
  }
  p.terminal_bands = terminal_bands(s, ego.l_m, vehicles);
  return p;
}

namespace {

// The plan the ego is committed to (docs/simulation.md, "Committed plan and safe continuation"):
// the jerk schedule of the last adopted plan from its start step, then a continuation: settle
// the acceleration to 0 at j_max and hold the speed (kHold), or brake to a stop (kStop).
struct Committed {
  enum class Continuation { kHold, kStop };
  bool valid = false;
  bool verified = false;          // verify() passed when it was adopted
  long k0 = 0;                    // control step where the plan was adopted
  std::vector<double> jerk_mps3;  // one per lattice step of dt
  Continuation cont = Continuation::kHold;
};

// The jerk the committed plan applies at time t (control step grid), and until when it holds.
double committed_jerk(const Committed& c, const EgoKinematics& x, double t, double t1, double T,
                      double dt, const dmdp::LatticeParams& lat, double* until) {
  const double t0 = static_cast<double>(c.k0) * T;
  const double tau = (t - t0) / dt;
  const auto n = static_cast<long>(c.jerk_mps3.size());
  const long idx = static_cast<long>(std::floor(tau + 1e-9));
  if (idx < n) {
    *until = std::min(t1, t0 + static_cast<double>(idx + 1) * dt);
    return c.jerk_mps3[static_cast<std::size_t>(idx)];
  }
  *until = t1;
  const double h = t1 - t;
  if (c.cont == Committed::Continuation::kStop) return fallback_jerk(x.a_mps2, lat.j_max_mps3, lat.a_max_mps2, h);
  return std::clamp(-x.a_mps2 / h, -lat.j_max_mps3, lat.j_max_mps3);
}

// One control period [kT, (k+1)T] of the committed plan (split where its jerk changes).
EgoKinematics committed_step(const Committed& c, EgoKinematics x, long k, double T,
                             const dmdp::LatticeParams& lat, double* first_jerk) {
  const double t1 = static_cast<double>(k + 1) * T;
  double t = static_cast<double>(k) * T;
  bool first = true;
  for (int guard = 0; guard < 64 && t < t1 - 1e-12; ++guard) {
    double until = t1;
    const double j = committed_jerk(c, x, t, t1, T, lat.dt_s, lat, &until);
    if (first && first_jerk) *first_jerk = j;
    first = false;
    if (until <= t + 1e-12) until = t1;
    x = integrate_jerk(x, j, until - t);
    // In the continuation, land exactly on a = 0 (settled, or stopped).
    const double tau = (until - static_cast<double>(c.k0) * T) / lat.dt_s;
    if (std::abs(x.a_mps2) < 1e-9 && tau > static_cast<double>(c.jerk_mps3.size()) - 1e-9)
      x.a_mps2 = 0.0;
    t = until;
  }
  return x;
}

struct Predicted {
  double l_m, v_mps;  // measured at the plan's step
  dmdp::ZoneOffsets o;
};

constexpr double kVerifyMargin = 1e-6;  // [m] against rounding between prediction and measurement

bool in_zone(const Predicted& p, double dt_from_now, double l_m) {
  const double q = p.l_m + p.v_mps * dt_from_now;
  return l_m >= q + p.o.pr_m - kVerifyMargin && l_m <= q + p.o.pf_m + kVerifyMargin;
}

// True if executing `c` from step k (state x) keeps the ego outside every predicted prohibited
// zone where l >= merge_start at every control step up to k_end: stepped exactly as the
// simulator will execute it until the plan has ended and the continuation is at rest in
// acceleration, then in closed form (ego and zones both at constant speed: the relative motion is
// linear, so the two ends of the interval decide).
bool verify(const scenario::Scenario& s, const Committed& c, long k, EgoKinematics x,
            const std::vector<Predicted>& pred, long k_end) {
  const double T = s.planner.control_period_s, ms = s.road.merge_start_m;
  const auto& lat = s.planner.lattice;
  const double t_now = static_cast<double>(k) * T;
  const long plan_end = c.k0 + static_cast<long>(std::ceil(
      static_cast<double>(c.jerk_mps3.size()) * lat.dt_s / T - 1e-9));
  for (long i = k; i <= k_end; ++i) {
    const double ti = static_cast<double>(i) * T - t_now;
    if (x.l_m >= ms)
      for (const Predicted& p : pred)
        if (in_zone(p, ti, x.l_m)) return false;
    if (i >= plan_end && x.a_mps2 == 0.0) {
      // Constant speed from here to k_end.
      const double te = static_cast<double>(k_end) * T - t_now;
      if (x.v_mps <= 0.0 && x.l_m < ms) return true;
      double ta = ti;  // first time at or beyond the merge start
      if (x.l_m < ms) ta = ti + (ms - x.l_m) / x.v_mps;
      if (ta > te) return true;
      for (const Predicted& p : pred) {
        const double la = x.l_m + x.v_mps * (ta - ti), le = x.l_m + x.v_mps * (te - ti);
        const double qa = p.l_m + p.v_mps * ta, qe = p.l_m + p.v_mps * te;
        const bool behind = la < qa + p.o.pr_m - kVerifyMargin && le < qe + p.o.pr_m - kVerifyMargin;
        const bool ahead = la > qa + p.o.pf_m + kVerifyMargin && le > qe + p.o.pf_m + kVerifyMargin;
        if (!behind && !ahead) return false;
      }
      return true;
    }
    if (i == k_end) break;
    x = committed_step(c, x, i, T, lat, nullptr);
  }
  return true;
}

}  // namespace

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
    planner.plan(make_problem(s, ego, samples_at(motions, 0.0), false), lat);
  }
  bool merged = false;
  Committed committed;  // DMDP: the last adopted plan and its continuation
  double standstill_since = -1;
  const long max_steps = static_cast<long>(std::ceil(s.sim.duration_s / T - 1e-9));

  for (long k = 0;; ++k) {
    StepRecord r;
    r.t_s = static_cast<double>(k) * T;
    r.a_mps2 = ego.a_mps2;
    r.v_mps = ego.v_mps;
    r.l_m = ego.l_m;
    r.vehicles = samples_at(motions, r.t_s);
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
      double j = 0.0;
      // Which plan to execute (docs/simulation.md, "Committed plan and safe continuation"): the
      // new plan if it is feasible and verified; else the committed plan if it still verifies
      // against the current measurement; else the new plan if it is feasible (safe over its
      // horizon); else whatever is committed; else the braking fallback.
      std::vector<Predicted> pred;
      for (std::size_t i = 0; i < r.vehicles.size(); ++i)
        pred.push_back({r.vehicles[i].l_m, r.vehicles[i].v_mps,
                        scenario::zone_offsets(s.vehicles[i].zones, r.vehicles[i].v_mps,
                                               s.vehicles[i].length_m, s.ego.length_m)});
      auto verify_some = [&](Committed& c) {
        for (const auto cont : {c.cont, c.cont == Committed::Continuation::kHold
                                            ? Committed::Continuation::kStop
                                            : Committed::Continuation::kHold}) {
          Committed trial = c;
          trial.cont = cont;
          if (verify(s, trial, k, ego, pred, max_steps)) {
            c.cont = cont;
            return true;
          }
        }
        return false;
      };
      bool adopted = false;
      // (With thinning a feasible plan may be truncated: its schedule is shorter, and the
      // continuation starts earlier; verify() checks it like any other.)
      const bool usable = res.feasible() && !res.jerk_mps3.empty();
      if (usable) {
        Committed c;
        c.valid = true;
        c.k0 = k;
        c.jerk_mps3 = res.jerk_mps3;
        c.cont = Committed::Continuation::kHold;
        c.verified = verify_some(c);
        if (!c.verified && committed.valid) committed.verified = verify_some(committed);
        if (c.verified || !committed.valid || !committed.verified) {
          committed = std::move(c);
          adopted = true;
        } else {
          ++run.kept_plans;
        }
      } else {
        r.feasible = false;
        ++run.fallbacks;
        if (run.first_fallback_t_s < 0) run.first_fallback_t_s = r.t_s;
      }
      r.adopted = adopted;
      if (committed.valid) {
        next = committed_step(committed, ego, k, T, lat, &j);
      } else {
        r.braking = true;
        ++run.braking_fallbacks;
        j = fallback_jerk(ego.a_mps2, lat.j_max_mps3, lat.a_max_mps2, T);
        next = integrate_jerk(ego, j, T);
      }
      r.j_mps3 = j;
      if (options.on_plan) options.on_plan(r, res);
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
