#pragma once
// What the planner is asked: the ego's measured state, its speed-limit profile and the other
// vehicles' predicted zones (docs/model.md §2).
#include <limits>
#include <vector>

#include "merge/dmdp/status.hpp"

namespace merge::dmdp {

/// The ego's measured longitudinal state on the ramp coordinate (the ramp projected onto the
/// target lane). It need not lie on any lattice: the lattice is anchored at it.
struct EgoState {
  double a_mps2 = 0.0;  // [m/s^2] acceleration
  double v_mps = 0.0;   // [m/s] speed, >= 0
  double l_m = 0.0;     // [m] position
};

/// One control point of the speed limit profile.
struct SpeedLimitPoint {
  double l_m = 0.0;    // [m] position
  double v_mps = 0.0;  // [m/s] limit there, >= 0
};

/// v_max(l): piecewise linear through the points (strictly increasing l), constant beyond the
/// first and the last point. At least one point.
struct SpeedLimit {
  std::vector<SpeedLimitPoint> points;

  /// [m/s] the limit at position l_m.
  double at(double l_m) const;
  /// A constant limit everywhere.
  static SpeedLimit constant(double v_mps) { return SpeedLimit{{{0.0, v_mps}}}; }
};

/// The four bounds around one other vehicle at one time, on the ego's position coordinate:
/// cr <= pr <= pf <= cf. [pr, pf] is prohibited; [cr, pr) and (pf, cf] are caution zones.
struct ZoneBounds {
  double cr_m = 0;  // [m] rear caution bound (ideal distance behind the vehicle)
  double pr_m = 0;  // [m] rear prohibited bound
  double pf_m = 0;  // [m] front prohibited bound
  double cf_m = 0;  // [m] front caution bound (ideal distance ahead of the vehicle)
};

/// True when l_m is inside the prohibited zone [pr, pf].
inline bool in_prohibited_zone(const ZoneBounds& z, double l_m) {
  return l_m >= z.pr_m && l_m <= z.pf_m;
}

/// Zone sizes as metre offsets from a vehicle's predicted position p(t): the bounds are
/// p(t) + offset. Normally cr < pr < 0 < pf < cf.
struct ZoneOffsets {
  double cr_m = -40, pr_m = -15, pf_m = 15, cf_m = 40;  // [m]
};

/// Another vehicle as the planner sees it: its zone bounds at every time step k = 0..n_t.
struct Obstacle {
  std::vector<ZoneBounds> at_step;  // at least horizon_steps + 1 entries (extra ones unused)
};

/// The paper's linear prediction: the vehicle keeps speed `speed_mps` from `position_m` at t = 0,
/// and its zones are the offsets around it, for steps 0..horizon_steps of length dt_s.
Obstacle predict_constant_speed(double position_m, double speed_mps, const ZoneOffsets& offsets,
                                double dt_s, int horizon_steps);

/// A closed interval of positions.
struct PositionInterval {
  double lo_m = 0;  // [m]
  double hi_m = 0;  // [m], >= lo_m
};

/// A condition on the end of the horizon (k = n_t), the project's addition to the model
/// (docs/model.md §2.5): which end states are prohibited (value 0), by
/// position and *settled speed* v + a|a| / (2 j_max), the speed once the acceleration is brought
/// to 0 at the largest jerk. Settled speeds are cut into rows of `speed_step_mps` from 0: row i
/// covers [i step, (i+1) step); a settled speed below 0 uses row 0 and one beyond the last row
/// uses the last. `forbidden[i]` lists the prohibited position intervals of row i (sorted by
/// lo_m, disjoint). Empty (the default): no condition, as in the paper. Used to ask that a plan
/// end where a safe continuation exists (docs/simulation.md).
struct TerminalSet {
  double speed_step_mps = 0.1;                            // [m/s], > 0
  std::vector<std::vector<PositionInterval>> forbidden;  // one list a speed row

  bool empty() const { return forbidden.empty(); }
  /// The forbidden intervals of the row of a settled speed (an empty set has none).
  const std::vector<PositionInterval>& row(double v_settled_mps) const;
  /// True if an end state at l_m with this settled speed is prohibited.
  bool excludes(double l_m, double v_settled_mps) const;
};

/// [m/s] v + a|a| / (2 j_max).
inline double settled_speed(double a_mps2, double v_mps, double j_max_mps3) {
  return v_mps + a_mps2 * (a_mps2 < 0 ? -a_mps2 : a_mps2) / (2.0 * j_max_mps3);
}

struct Problem {
  EgoState ego;
  SpeedLimit speed_limit = SpeedLimit::constant(30.0);
  std::vector<Obstacle> obstacles;
  /// [m] zones act only at positions >= this (where the ramp runs beside the target lane);
  /// -infinity (the default) makes them act everywhere, as in the paper.
  double zones_from_m = -std::numeric_limits<double>::infinity();
  /// End-of-horizon condition (empty, the default: none, as in the paper).
  TerminalSet terminal;
};

/// Checks the problem against the parameters (initial state, speed limit, obstacle bounds).
Status validate(const Problem& problem, int horizon_steps, double v_cap_mps);

/// True when a and b hold the same numbers, bit for bit, in lists of the same sizes. The planner
/// is deterministic, so identical problems (with identical parameters) get identical results.
bool identical(const Problem& a, const Problem& b);

}  // namespace merge::dmdp
