#pragma once
// The exact motion of a target-lane vehicle under its behaviour (merge::scenario::Behaviour):
// piecewise constant acceleration, integrated in closed form (no time stepping).
#include <vector>

#include "merge/scenario/vehicle.hpp"

namespace merge::sim {

/// A vehicle's kinematic state.
struct MotionState {
  double l_m = 0;     // [m] front-bumper position
  double v_mps = 0;   // [m/s] speed
  double a_mps2 = 0;  // [m/s^2] acceleration
};

/// One piece of constant acceleration, from t0_s until the next piece.
struct MotionSegment {
  double t0_s = 0;    // [s] start
  double l0_m = 0;    // [m] position at t0_s
  double v0_mps = 0;  // [m/s] speed at t0_s
  double a_mps2 = 0;  // [m/s^2] constant acceleration of the piece
};

/// The whole motion of one vehicle, from t = 0 on. A speed change (t, v, a) starts a piece of
/// acceleration sign(v - v(t))*a at t that lasts until v is reached (then 0) or the next change.
class VehicleMotion {
 public:
  VehicleMotion() = default;
  VehicleMotion(double l0_m, double v0_mps, const scenario::Behaviour& behaviour);
  explicit VehicleMotion(const scenario::Vehicle& v)
      : VehicleMotion(v.l_m, v.v_mps, v.behaviour) {}

  /// The exact state at time t_s >= 0 (the acceleration is that of the piece containing t_s).
  MotionState at(double t_s) const;
  const std::vector<MotionSegment>& segments() const { return segments_; }

 private:
  std::vector<MotionSegment> segments_;
};

}  // namespace merge::sim
