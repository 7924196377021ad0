#pragma once
// Random merge scenarios for safety and liveness studies (docs/safety.md).
//
// One seed gives one scenario, the same on every run. The road, the ego's speed-limit profile
// and the ego come first; then the generator draws a *witness*: a simple motion of the ego that
// respects its limits and either merges into the traffic or stops before the merge section. Each
// target-lane vehicle is then drawn so that the traffic is physically consistent (no vehicle
// ever comes within 2 m of the one ahead of it, over the whole run) and leaves the witness safe
// (outside every prohibited zone from the merge start on, with the RSS distance to every
// neighbour once it is beside the target lane); a vehicle that does not fit is drawn again (up
// to 30 times, then left out). So every generated scenario has a safe solution, shown by a motion
// that never looks at the planner: a planner that fails on it has failed, no scenario is dropped.
#include <cstdint>
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"

namespace merge::study {

/// How the target-lane vehicles drive.
enum class TrafficKind {
  kConstant,      // constant speed (the constant-speed prediction is exact)
  kWithinBounds,  // 1-3 scripted speed changes with |a| <= the bounds below
  kBeyondBounds,  // 1-3 scripted speed changes at 2.5-5 m/s^2 (beyond the bounds)
};
const char* to_string(TrafficKind k);  // "constant", "within_bounds", "beyond_bounds"

struct GeneratorOptions {
  TrafficKind traffic = TrafficKind::kConstant;
  double traffic_accel_mps2 = 2.0;  // [m/s^2] largest acceleration of within-bounds traffic
  double traffic_decel_mps2 = 2.0;  // [m/s^2] largest braking of within-bounds traffic
  dmdp::LatticeParams grid = scenario::PlannerSettings::default_lattice();  // planner grid
  double duration_s = 40.0;         // [s] the run's length (the ego stays in control to the end)
  /// The merge start at least as far ahead as the ego needs to stop at 1.5 m/s^2 (and the
  /// witness a stop when no merge fits): the one motion that is safe whatever the traffic does.
  /// Always on for traffic that changes its speed.
  bool stoppable_start = false;
};

/// The motion that shows the scenario has a safe solution: from t = start_s the ego changes its
/// speed to target_speed_mps (jerk-limited at 1 m/s^3, |a| <= accel_mps2), then holds it; a stop
/// witness (target 0) ends before the merge start.
struct Witness {
  bool stops = false;            // true: stops before the merge section; false: merges
  double target_speed_mps = 0;   // [m/s]
  double accel_mps2 = 1;         // [m/s^2]
  double start_s = 0;            // [s]
};

struct GeneratedScenario {
  scenario::Scenario scenario;
  Witness witness;
  int vehicles_left_out = 0;  // vehicles that found no consistent place after 30 draws
};

/// The scenario of `seed` ("random-<seed>").
GeneratedScenario generate_scenario(std::uint64_t seed, const GeneratorOptions& options);

/// One sample of the witness motion.
struct WitnessSample {
  double t_s, l_m, v_mps, a_mps2;
};
/// The witness motion from the ego's initial state, sampled every dt_s up to duration_s.
std::vector<WitnessSample> witness_motion(const scenario::Ego& ego, const Witness& w,
                                          double duration_s, double dt_s);

/// The reference grids by name: "R1" (dt 0.5 s, dj 0.5 m/s^3, 0.5 m cells: the shipped default),
/// "R0" (dt 0.5 s, dj 1 m/s^3, the exact lattice), "coarse" (dt 1 s, dj 1 m/s^3, 8 s horizon,
/// 1 m cells); j_max 2, a_max 2, v_cap 35, gamma 0.95. Throws std::invalid_argument otherwise.
dmdp::LatticeParams reference_grid(const std::string& name, int threads);

}  // namespace merge::study
