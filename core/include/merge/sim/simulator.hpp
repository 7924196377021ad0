#pragma once
// The closed-loop simulator (docs/simulation.md). Every control period T (scenario
// planner.control_period_s, 0.1 s by default):
//   1. the vehicles' states are measured (exact, from their behaviour);
//   2. the merge rule and the stop rules are checked;
//   3. the ego's planner decides: DMDP plans from the ego's exact state with every vehicle predicted
//      at constant speed (its measured speed) and executes, for T, the new plan if it verifies
//      (plan + continuation clear of the predicted zones to the end of the run), else the
//      committed plan (docs/simulation.md, "Which plan is executed"); the IDM baseline commands an
//      acceleration held for T;
//   4. the ego is integrated exactly over T (constant jerk, resp. constant acceleration), never
//      below v = 0.
#include <functional>
#include <string>
#include <vector>

#include "merge/dmdp/planner.hpp"
#include "merge/scenario/scenario.hpp"
#include "merge/sim/behaviour.hpp"

namespace merge::sim {

enum class PlannerKind { kDmdp, kIdm };
const char* to_string(PlannerKind k);  // "dmdp", "idm"

/// One vehicle's measured state at a control step.
struct VehicleSample {
  double l_m = 0;    // [m] front-bumper position
  double v_mps = 0;  // [m/s]
  double a_mps2 = 0; // [m/s^2]
};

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
  bool planned = false;    // a decision was made at this step (false at the last record)
  bool feasible = true;    // DMDP: the plan was feasible (false: a fallback was applied: the
                           // committed plan, else braking)
  bool adopted = true;     // DMDP: the new plan was executed (false: the committed plan, its
                           // continuation or the braking fallback; docs/simulation.md)
  bool braking = false;    // DMDP: the braking fallback was applied (nothing was committed)
  double plan_ms = 0;      // [ms] planner time (DMDP: PlanStats::total_ms; IDM: measured)
  std::int64_t states = 0; // DMDP: PlanStats::states
  std::vector<VehicleSample> vehicles;  // every vehicle, in scenario order
};

/// When and how the ego merged.
struct MergeEvent {
  bool merged = false;       // the ego changed lanes
  bool at_lane_end = false;  // it happened at the lane end (the last chance)
  bool violation = false;    // it reached the lane end inside a prohibited zone: not merged
  int step = -1;             // index into Run::steps
  double t_s = 0, l_m = 0;   // [s], [m]
};

enum class EndReason {
  kDuration,      // sim.duration_s reached
  kAfterMerge,    // sim.after_merge_s elapsed after the merge
  kStandstill,    // unmerged ego stood still for sim.standstill_stop_s
  kLaneEnd,       // reached the lane end inside a prohibited zone (a violation)
  kPlannerError,  // the DMDP planner refused a request (status not ok): see Run::error
};
const char* to_string(EndReason r);

struct Run {
  std::string scenario_name;
  PlannerKind planner = PlannerKind::kDmdp;
  std::vector<StepRecord> steps;   // t = 0, T, 2T, ...; the last one has planned = false
  MergeEvent merge;
  EndReason end = EndReason::kDuration;
  std::string error;               // planner refusal message (kPlannerError)
  int fallbacks = 0;               // DMDP plans that were not feasible (a fallback was applied)
  double first_fallback_t_s = -1;  // [s] first of them, -1 none
  int braking_fallbacks = 0;       // steps where the braking fallback was applied
  int kept_plans = 0;              // feasible plans set aside for the committed plan (which
                                   // still verified; the new one did not)
  bool failed() const { return end == EndReason::kPlannerError || end == EndReason::kLaneEnd; }
};

struct SimOptions {
  PlannerKind planner = PlannerKind::kDmdp;
  /// Called after every DMDP plan (the plan is valid only during the call), e.g. for figures.
  std::function<void(const StepRecord&, const dmdp::PlanResult&)> on_plan;
};

/// The state of the ego after `T` seconds of constant jerk `j` from (a, v, l), exactly; if the
/// speed would become negative the ego stops at the first time v = 0 and stays (a = 0).
struct EgoKinematics {
  double a_mps2 = 0, v_mps = 0, l_m = 0;
};
EgoKinematics integrate_jerk(const EgoKinematics& s, double j_mps3, double T_s);

/// The firmest braking the limits allow for one period: jerk -j_max until a = -a_max
/// (the jerk that reaches -a_max exactly at the period's end when that is gentler).
double fallback_jerk(double a_mps2, double j_max_mps3, double a_max_mps2, double T_s);

/// The merge rule's zone test: the ego's relation to one vehicle's real zones.
enum class ZoneRelation { kFree, kCaution, kProhibited };
ZoneRelation zone_relation(const dmdp::ZoneBounds& z, double l_m);

/// Every vehicle's state at t = 0, from its behaviour (scenario order): what the planner is
/// given at the first control step.
std::vector<VehicleSample> initial_samples(const scenario::Scenario& s);

/// The bounds around every vehicle at its measured state (scenario order).
std::vector<dmdp::ZoneBounds> real_zones(const scenario::Scenario& s,
                                         const std::vector<VehicleSample>& vehicles);

/// The end-of-horizon safe set make_problem asks for (docs/simulation.md, "Committed plan and
/// safe continuation"): at t = n_t dt, an end state between the predicted (inflated) prohibited
/// zones must have a settled speed no faster than every vehicle ahead and no slower than every
/// vehicle behind (+-0.25 m/s), so that holding that speed stays clear; before the merge section
/// it may instead be able to stop (jerk-limited) before merge_start_m.
std::vector<dmdp::TerminalBand> terminal_bands(const scenario::Scenario& s, double ego_l_m,
                                               const std::vector<VehicleSample>& vehicles);

/// The planner's problem at one step (exposed for tests and the plan command). Its zones are
/// inflated to cover the motion between lattice times (see docs/simulation.md) and it carries
/// terminal_bands().
dmdp::Problem make_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                           const std::vector<VehicleSample>& vehicles, bool merged);

/// Runs the closed loop. Never throws for a valid scenario.
Run simulate(const scenario::Scenario& s, const SimOptions& options = {});

}  // namespace merge::sim
