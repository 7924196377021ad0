#pragma once
// What the DMDP ego expects the other vehicles to do (docs/simulation.md, "Prediction"): from
// each vehicle's measured position and speed, an interval that holds its front position at
// every time ahead.
//   - constant speed (the paper's linear prediction): the interval is the point p + v tau;
//   - bounded acceleration: every motion with acceleration in [-decel, +accel] and speed in
//     [0, v_cap]: from braking at decel to a stop up to accelerating at accel to v_cap. Beyond
//     `frozen_after_s` (the planning horizon) the interval keeps its width and moves at the
//     measured speed: the planner re-measures every period, and an interval that grew for ever
//     would leave no gap in any traffic.
#include <vector>

#include "merge/dmdp/problem.hpp"
#include "merge/scenario/scenario.hpp"

namespace merge::sim {

/// One vehicle's measured state at a control step.
struct VehicleSample {
  double l_m = 0;     // [m] front-bumper position
  double v_mps = 0;   // [m/s]
  double a_mps2 = 0;  // [m/s^2]
};

/// One vehicle's predicted front position: [lo_m(tau), hi_m(tau)] for tau >= 0 seconds after
/// the measurement.
struct PredictedVehicle {
  double l_m = 0, v_mps = 0;       // measured
  double length_m = 5;             // [m]
  dmdp::ZoneOffsets offsets;       // its zones at the measured speed
  bool bounded = false;
  double accel_mps2 = 0, decel_mps2 = 0, v_cap_mps = 0;  // bounded only
  double frozen_after_s = 0;       // [s] bounded only

  double lo_m(double tau_s) const;  // [m] the rearmost position it can have at tau
  double hi_m(double tau_s) const;  // [m] the foremost
};

/// Every vehicle of the scenario predicted from its sample (scenario order), with the scenario's
/// prediction settings (the planner's v_cap bounds the speed; horizon = n_t dt). Its prohibited
/// zone is grown where needed to contain the overlap of the bodies.
std::vector<PredictedVehicle> predict(const scenario::Scenario& s,
                                      const std::vector<VehicleSample>& vehicles);

/// The same measurement as exact points (a zero-width prediction: what the merge rule and the
/// real zones use).
std::vector<PredictedVehicle> measured(const scenario::Scenario& s,
                                       const std::vector<VehicleSample>& vehicles);

}  // namespace merge::sim
