#pragma once
// A merge scenario: the road, the ego's speed-limit profile, the ego, the target-lane vehicles,
// the planner settings, the IDM baseline's parameters and the simulation settings. SI units.
// Its JSON file format is described in docs/scenario-format.md (merge/scenario/scenario_io.hpp).
#include <string>
#include <vector>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/scenario/traffic.hpp"
#include "merge/scenario/vehicle.hpp"

namespace merge::scenario {

/// The version of the scenario file format written by save_scenario; the loader reads
/// kOldestFormatVersion..kFormatVersion (version 1 has no "traffic" block).
inline constexpr int kFormatVersion = 2;
inline constexpr int kOldestFormatVersion = 1;

/// The road on the common longitudinal axis (the ramp projected onto the target lane).
struct Road {
  double merge_start_m = 100.0;  // [m] where the ramp starts to run beside the target lane
  double merge_by_m = 250.0;     // [m] from here on the ego accepts any gap outside the
                                 //     prohibited zones (see docs/simulation.md), in
                                 //     [merge_start_m, lane_end_m]
  double lane_end_m = 450.0;     // [m] where the ego's lane ends, > merge_start_m
  double target_lane_speed_limit_mps = 22.22;  // [m/s] v_max once merged (both planners), > 0
};

/// The ego's initial state.
struct Ego {
  double l_m = 0.0;       // [m] front-bumper position
  double v_mps = 20.0;    // [m/s] speed, >= 0
  double a_mps2 = 0.0;    // [m/s^2] acceleration
  double length_m = 5.0;  // [m] length, > 0
};

/// Which closed loop the DMDP ego runs (docs/simulation.md).
enum class PlannerModel {
  kSafe,   // the product's: widened zones, end-of-horizon condition, verified committed plans,
           // graded fallbacks (the default)
  kPaper,  // the paper's: the zones as given, no end-of-horizon condition, the new plan executed
           // whenever it is feasible, else the firmest braking
};

/// How the DMDP ego predicts the other vehicles (docs/simulation.md, "Prediction").
enum class PredictionKind {
  kConstantSpeed,        // the paper's linear prediction from the measured speed
  kBoundedAcceleration,  // every motion with acceleration in [-decel, +accel], speed in [0, v_cap]
};
struct PredictionSettings {
  PredictionKind kind = PredictionKind::kConstantSpeed;
  double accel_mps2 = 2.0;  // [m/s^2] kBoundedAcceleration: largest acceleration, >= 0
  double decel_mps2 = 2.0;  // [m/s^2] kBoundedAcceleration: largest braking, >= 0
};

/// The DMDP planner's settings: the lattice (mirrors dmdp::LatticeParams), the control period,
/// the closed-loop model and the prediction.
struct PlannerSettings {
  dmdp::LatticeParams lattice = default_lattice();
  double control_period_s = 0.1;  // [s] re-plan every period, > 0
  PlannerModel model = PlannerModel::kSafe;
  PredictionSettings prediction;

  /// Whether the DMDP ego predicts the others at constant speed: the paper model always does,
  /// whatever `prediction` says.
  bool predicts_constant_speed() const {
    return model == PlannerModel::kPaper || prediction.kind == PredictionKind::kConstantSpeed;
  }

  /// The project's reference grid: dt 0.5, dj 0.5, j_max 2, a_max 2, v_cap 35, 10 s horizon,
  /// gamma 0.95, 0.5 m position cells, 2 threads.
  static dmdp::LatticeParams default_lattice() {
    dmdp::LatticeParams p;
    p.dt_s = 0.5;
    p.dj_mps3 = 0.5;
    p.j_max_mps3 = 2.0;
    p.a_max_mps2 = 2.0;
    p.v_cap_mps = 35.0;
    p.horizon_steps = 20;
    p.gamma = 0.95;
    p.thinning = {1, 0.5};
    p.threads = 2;
    return p;
  }
};

/// The Intelligent Driver Model (Treiber, Hennecke, Helbing 2000). Defaults: the paper's Table 1
/// (T 1.6 s, a 0.73 m/s^2, b 1.67 m/s^2, delta 4, s0 2 m). The desired speed is not a parameter:
/// it is v_max at the ego's position.
struct IdmParams {
  double time_gap_s = 1.6;          // [s] T, safe time headway, >= 0
  double max_accel_mps2 = 0.73;     // [m/s^2] a, maximum acceleration, > 0
  double comfort_decel_mps2 = 1.67; // [m/s^2] b, comfortable deceleration, > 0
  double delta = 4.0;               // [-] acceleration exponent, > 0
  double min_gap_m = 2.0;           // [m] s0, jam distance, >= 0
  double max_decel_mps2 = 9.0;      // [m/s^2] the output is clamped to >= -max_decel (physics)
};

/// The parameters of the RSS safe distance (merge/sim/rss.hpp) the merge rule asks of the gap to
/// the new leader and to the new follower. Defaults: a mild highway setting (docs/simulation.md,
/// "Merge rule"); larger response times and accelerations, a smaller b_min or a larger b_max
/// are stricter.
struct RssParams {
  double response_time_s = 0.5;             // [s] rho, >= 0
  double accel_during_response_mps2 = 1.0;  // [m/s^2] a_acc, >= 0
  double min_brake_rear_mps2 = 5.0;         // [m/s^2] b_min, > 0: the rear vehicle brakes at least this
  double max_brake_front_mps2 = 6.0;        // [m/s^2] b_max, >= b_min: the front one at most this
};

/// When the ego may change lanes (docs/simulation.md, "Merge rule").
struct MergeRule {
  RssParams rss;  // the gap to the new leader and to the new follower is at least the RSS distance
};

/// The closed-loop run.
struct SimSettings {
  double duration_s = 40.0;         // [s] longest simulated time, > 0
  double after_merge_s = 10.0;      // [s] keep simulating (and controlling) this long after the merge, >= 0
  double standstill_stop_s = 5.0;   // [s] stop after the unmerged ego stood still this long
                                    //     before the lane end (0: never)
};

struct Scenario {
  int version = kFormatVersion;   // file format version
  std::string name;               // short name ("paper_scenario1")
  std::string description;        // one sentence: what the scenario shows
  Road road;
  dmdp::SpeedLimit speed_limit = dmdp::SpeedLimit::constant(22.22);  // ramp v_max(l), unmerged
  Ego ego;
  std::vector<Vehicle> vehicles;  // the target-lane vehicles (ids unique)
  PlannerSettings planner;
  IdmParams idm;
  MergeRule merge_rule;
  SimSettings sim;
  TrafficSpec traffic;            // where the other vehicles come from (docs/sumo.md)
};

}  // namespace merge::scenario
