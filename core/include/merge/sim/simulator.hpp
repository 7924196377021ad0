#pragma once
// The closed-loop simulator (docs/simulation.md). Every control period T (scenario
// planner.control_period_s, 0.1 s by default):
//   1. the world (world.hpp) measures the vehicles: the internal world exactly, from their
//      behaviours; another engine (the SUMO layer) from its own simulation;
//   2. the merge rule (merge_rule.hpp), the collision check and the stop rules are applied;
//   3. the ego's planner decides: the DMDP ego (safe model) plans from its exact state with the
//      predicted vehicles and executes the first motion that verifies (committed_plan.hpp): the
//      new plan, else the committed one, else a relaxed plan, else a backup speed change; the
//      paper model executes every feasible new plan and brakes otherwise; the IDM baseline
//      commands an acceleration held for T;
//   4. the world moves the ego over T as commanded (internal: exactly, constant jerk, never
//      below v = 0) and changes its lane at the merge. A world with its own driver (SUMO's)
//      drives the ego instead: the loop only records and judges.
// Before and after the merge the ego stays under control until the run ends.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "merge/dmdp/planner.hpp"
#include "merge/scenario/scenario.hpp"
#include "merge/sim/behaviour.hpp"
#include "merge/sim/kinematics.hpp"
#include "merge/sim/merge_rule.hpp"
#include "merge/sim/plan_ahead.hpp"
#include "merge/sim/prediction.hpp"
#include "merge/sim/world.hpp"

namespace merge::sim {

/// Who drives the ego: the DMDP planner, the IDM baseline, or the world's own driver (the SUMO
/// world: SUMO's Krauss and LC2013).
enum class PlannerKind { kDmdp, kIdm, kWorldDriver };
const char* to_string(PlannerKind k);  // "dmdp", "idm", "world"

/// What the ego executed at a control step.
enum class Decision {
  kNewPlan,      // DMDP: the new plan (feasible and verified)
  kCommitted,    // DMDP: the committed motion (still verified; the new plan was not)
  kRelaxedPlan,  // DMDP: the plan of the problem without the end-of-horizon condition, verified
  kBackup,       // DMDP: a verified backup speed change (no plan verified)
  kNominalOnly,  // DMDP, bounded prediction: nothing verified against it; the first motion
                 // verified against the constant-speed prediction
  kUnverified,   // DMDP: nothing verified; the motion that stays safe longest
  kBraking,      // DMDP paper model: no feasible plan, the firmest braking
  kIdm,          // the IDM baseline's command
  kWorldDriver,  // the world's own driver moved the ego
  kNone,         // no decision (the last record)
};
const char* to_string(Decision d);

/// One control step: the state at t_s and what was decided there.
struct StepRecord {
  double t_s = 0;          // [s]
  double a_mps2 = 0;       // [m/s^2] ego acceleration at t_s
  double v_mps = 0;        // [m/s] ego speed at t_s
  double l_m = 0;          // [m] ego front position at t_s
  double j_mps3 = 0;       // [m/s^3] jerk over the next period (IDM: its change of command / T)
  double v_max_mps = 0;    // [m/s] speed limit at l_m (ramp profile before the merge, target lane after)
  bool merged = false;     // merged at or before this step
  bool in_prohibited = false;  // inside a real vehicle's prohibited zone (only where l >= merge start)
  bool in_caution = false;     // inside a real vehicle's caution zone (idem), not prohibited
  int collision_with = -1;     // merged and the bodies overlap this vehicle's (index), else -1
  bool planned = false;    // a decision was made at this step (false at the last record)
  bool feasible = true;    // DMDP: the new plan was feasible
  Decision decision = Decision::kNone;
  double plan_ms = 0;      // [ms] planner time (DMDP: PlanStats::total_ms of the new plan; IDM: measured)
  std::int64_t states = 0; // DMDP: PlanStats::states
  std::vector<VehicleSample> vehicles;  // every vehicle, in Run::vehicles order (absent: NaN)
};

/// When and how the ego merged.
struct MergeEvent {
  bool merged = false;       // the ego changed lanes
  bool violation = false;    // it reached the lane end unmerged
  int step = -1;             // index into Run::steps
  double t_s = 0, l_m = 0;   // [s], [m]
};

enum class EndReason {
  kDuration,      // sim.duration_s reached
  kAfterMerge,    // sim.after_merge_s elapsed after the merge
  kStandstill,    // unmerged ego stood still for sim.standstill_stop_s
  kLaneEnd,       // reached the lane end unmerged (a violation)
  kCollision,     // merged, and its body overlapped another vehicle's
  kPlannerError,  // the DMDP planner refused a request (status not ok): see Run::error
  kLeftWorld,     // the ego left the world's road (its downstream end)
  kWorldError,    // the world failed (another engine's error): see Run::error
  kRecordingEnd,  // a replayed recording ended (replay_world.hpp) before any other reason
};
const char* to_string(EndReason r);

struct Run {
  std::string scenario_name;
  PlannerKind planner = PlannerKind::kDmdp;
  std::vector<StepRecord> steps;   // t = 0, T, 2T, ...; the last one has planned = false
  /// The vehicles of StepRecord::vehicles, in that order: the scenario's with the internal
  /// world, every vehicle the world showed (first appearance first) with another engine. Empty
  /// in a hand-made Run: then the scenario's (run_vehicles).
  std::vector<scenario::Vehicle> vehicles;
  MergeEvent merge;
  EndReason end = EndReason::kDuration;
  std::string error;               // planner refusal or world failure message
  int fallbacks = 0;               // DMDP plans that were not feasible
  double first_fallback_t_s = -1;  // [s] first of them, -1 none
  int kept_plans = 0;              // feasible plans set aside for the committed motion
  int relaxed_steps = 0;           // steps that adopted a relaxed plan
  int backup_steps = 0;            // steps that adopted a backup speed change
  int nominal_steps = 0;           // bounded prediction: steps verified at constant speed only
  int unverified_steps = 0;        // steps where nothing verified
  int braking_steps = 0;           // paper model: steps of the firmest braking
  int plan_threads = 0;            // threads each recorded DMDP plan ran on (0: no DMDP run)
  bool planned_ahead = false;      // its plans were made two at a time (SimOptions::plan_ahead)
  bool took_known_plan = false;    // a step took SimOptions::known_plan instead of planning
  bool failed() const {
    return end == EndReason::kPlannerError || end == EndReason::kLaneEnd ||
           end == EndReason::kCollision || end == EndReason::kWorldError;
  }
};

struct SimOptions {
  PlannerKind planner = PlannerKind::kDmdp;
  /// Called after every DMDP plan with its problem (both valid only during the call).
  std::function<void(const StepRecord&, const dmdp::Problem&, const dmdp::PlanResult&)> on_plan;
  /// Called after every recorded step with the run so far (valid only during the call; its
  /// last step is the one just recorded). An exception it throws ends the call to simulate.
  std::function<void(const Run&)> on_step;
  /// The DMDP planner to plan with, whose buffers earlier runs have allocated (an editor's
  /// re-runs): the run plans no warm-up problems then. nullptr: a planner of the run's own,
  /// warmed up before the first step. The plans are the same either way; one run at a time.
  dmdp::Planner* dmdp_planner = nullptr;
  /// Plans the safe model's problems of the next steps ahead on a background thread while the
  /// loop plans the current one (merge/sim/plan_ahead.hpp): the same run, sooner on two cores;
  /// a world that cannot foresee its vehicles (SUMO) plans nothing ahead. nullptr: every plan in
  /// turn on the run's planner, `planner.lattice.threads` threads each.
  PlanAhead* plan_ahead = nullptr;
  /// A plan the caller has already made of one of the run's problems (an editor's first plan:
  /// the problem of the run's first step, sim::initial_problem): the safe model's step whose
  /// problem and lattice are identical to these takes `result` instead of planning it again.
  /// The planner is deterministic whatever its thread count, so the run is the same.
  struct KnownPlan {
    dmdp::Problem problem;
    dmdp::LatticeParams params;
    dmdp::PlanResult result;
  };
  const KnownPlan* known_plan = nullptr;  // (not owned; valid during the call)
};

/// Every vehicle's state at t = 0, from its behaviour (scenario order): what the planner is
/// given at the first control step.
std::vector<VehicleSample> initial_samples(const scenario::Scenario& s);

/// The problem the DMDP ego of the scenario's model was given at a recorded step of a run in the
/// internal world (the same as during the run: for figures, benchmarks and tests).
dmdp::Problem problem_at(const scenario::Scenario& s, const StepRecord& r);

/// The vehicles of the run's steps: Run::vehicles, or the scenario's when that is empty.
const std::vector<scenario::Vehicle>& run_vehicles(const Run& run, const scenario::Scenario& s);

/// Runs the closed loop in the internal world. Never throws for a valid scenario.
Run simulate(const scenario::Scenario& s, const SimOptions& options = {});

/// Runs the closed loop in `world` (started here). The planners see, at each step, the vehicles
/// the world has on the road; options.planner kWorldDriver needs a world that drives the ego,
/// the others one that does not (else the run ends at once with kPlannerError). Exceptions of
/// the world pass through.
Run simulate(const scenario::Scenario& s, World& world, const SimOptions& options = {});

}  // namespace merge::sim
