#pragma once
// The motion the safe model commits the ego to (docs/simulation.md, "Which motion is executed"):
// the jerk schedule of an adopted plan, then a continuation; and its verification against the
// prediction, with the merge rule and the lane end, up to the end of the run.
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/kinematics.hpp"
#include "merge/sim/prediction.hpp"

namespace merge::sim {

/// What the ego does once the plan's schedule has run out.
struct Continuation {
  enum class Kind {
    kHold,   // bring the acceleration to 0 at up to j_max, then keep the speed
    kSpeed,  // change the speed to target_mps with |a| <= accel_mps2, then keep it
  };
  Kind kind = Kind::kHold;
  double target_mps = 0;  // [m/s] kSpeed
  double accel_mps2 = 0;  // [m/s^2] kSpeed

  static Continuation hold() { return {}; }
  static Continuation speed(double target_mps, double accel_mps2) {
    return {Kind::kSpeed, target_mps, accel_mps2};
  }
};

/// Where a committed motion came from.
enum class MotionSource {
  kPlan,         // the planner's plan of the safe problem
  kRelaxedPlan,  // the plan of the problem without the end-of-horizon condition
  kBackup,       // a speed change from the ego's state (no plan)
};

struct CommittedMotion {
  long k0 = 0;                    // control step where it was adopted
  std::vector<double> jerk_mps3;  // one per lattice step of dt (empty for a backup)
  Continuation continuation;
  MotionSource source = MotionSource::kPlan;
};

/// The jerk the motion applies at control step k (from state x), for one period of T, split
/// where its jerk changes; the state one period later.
EgoKinematics motion_step(const CommittedMotion& c, EgoKinematics x, long k, double T_s,
                          const dmdp::LatticeParams& lat, double* first_jerk_mps3 = nullptr);

/// The result of a verification.
struct Verification {
  bool ok = false;
  long failed_at = -1;    // the first control step that fails (ok: -1)
  long failing_steps = 0; // how many steps fail (inside a zone; the lane end ends the count)
  bool lane_end = false;  // it reaches the lane end unmerged (a certain failure, not a predicted one)

  /// A better motion among failing ones: one that stays before the lane end, then fails later,
  /// then fails fewer steps.
  bool better_than(const Verification& o) const {
    if (lane_end != o.lane_end) return o.lane_end;
    return failed_at > o.failed_at || (failed_at == o.failed_at && failing_steps < o.failing_steps);
  }
};

/// Executes `c` from control step k (state x, merged or not) to k_end against the predicted
/// vehicles (measured at step k) and checks, at every control step: while not merged, never at
/// or past the lane end and, from the merge start on, outside every predicted prohibited zone;
/// the merge rule on the prediction decides when the ego merges; once merged, outside every
/// predicted prohibited zone (which contains the bodies' overlap).
Verification verify(const scenario::Scenario& s, const CommittedMotion& c, long k,
                    EgoKinematics x, bool merged, const std::vector<PredictedVehicle>& pred,
                    long k_end);

}  // namespace merge::sim
