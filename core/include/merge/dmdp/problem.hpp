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

/// A condition on the end of the horizon (k = n_t), an addition to the paper's model
/// (docs/model.md §2.5): an end state whose position lies in [l_lo_m, l_hi_m] must have a
/// settled speed within [v_lo_mps, v_hi_mps], else it is prohibited (value 0). The settled speed
/// is v + a|a| / (2 j_max): the speed once the acceleration is brought to 0 at the largest jerk.
/// Used to ask that a plan end where a safe continuation exists (docs/simulation.md).
struct TerminalBand {
  double l_lo_m = -std::numeric_limits<double>::infinity();  // [m]
  double l_hi_m = std::numeric_limits<double>::infinity();   // [m]
  double v_lo_mps = 0.0;                                     // [m/s]
  double v_hi_mps = std::numeric_limits<double>::infinity();  // [m/s]

  bool covers(double l_m) const { return l_m >= l_lo_m && l_m <= l_hi_m; }
  bool allows(double v_settled_mps) const { return v_settled_mps >= v_lo_mps && v_settled_mps <= v_hi_mps; }
};

/// [m/s] v + a|a| / (2 j_max).
inline double settled_speed(double a_mps2, double v_mps, double j_max_mps3) {
  return v_mps + a_mps2 * (a_mps2 < 0 ? -a_mps2 : a_mps2) / (2.0 * j_max_mps3);
}

/// True if some band excludes an end state of settled speed v_settled_mps at position l_m.
inline bool terminal_excluded(const std::vector<TerminalBand>& bands, double v_settled_mps,
                              double l_m) {
  for (const TerminalBand& b : bands)
    if (b.covers(l_m) && !b.allows(v_settled_mps)) return true;
  return false;
}

struct Problem {
  EgoState ego;
  SpeedLimit speed_limit = SpeedLimit::constant(30.0);
  std::vector<Obstacle> obstacles;
  /// [m] zones act only at positions >= this (where the ramp runs beside the target lane);
  /// -infinity (the default) makes them act everywhere, as in the paper.
  double zones_from_m = -std::numeric_limits<double>::infinity();
  /// End-of-horizon conditions (empty, the default: none, as in the paper).
  std::vector<TerminalBand> terminal_bands;
};

/// Checks the problem against the parameters (initial state, speed limit, obstacle bounds).
Status validate(const Problem& problem, int horizon_steps, double v_cap_mps);

}  // namespace merge::dmdp
