#pragma once
// The planner's problem at one control step (docs/simulation.md, "What the planner is asked").
//
// The safe model asks more than the paper:
//   - every prohibited zone contains the bodies' overlap (a collision) and is widened for the
//     motion between lattice times and for the entry into the merge section;
//   - while not merged, the end of the lane is a wall: a standing prohibited zone from
//     lane_end_m on (the last obstacle), and in the section the limit is the lower of the
//     ramp's and the target lane's (merging never leaves the ego above its new limit);
//   - the end of the horizon must admit a safe continuation (terminal_set()).
// The paper model asks exactly the paper's problem: the zones as given at the predicted
// positions, no wall, no end-of-horizon condition.
#include <vector>

#include "merge/dmdp/problem.hpp"
#include "merge/scenario/scenario.hpp"
#include "merge/sim/kinematics.hpp"
#include "merge/sim/prediction.hpp"

namespace merge::sim {

/// [s] how long after the end of the horizon the end-of-horizon condition asks the continuation
/// to stay safe: the rest of the run (duration_s - t_s - horizon), at least 0.
double continuation_horizon_s(const scenario::Scenario& s, double t_s);

/// The end-of-horizon condition (docs/simulation.md, "End-of-horizon condition"). An end state
/// (position l, settled speed u) is allowed when, holding u from there for `continuation_s`, the
/// ego stays behind or ahead of every predicted prohibited zone wherever the zones act (from the
/// merge start while not merged, everywhere once merged), or, before the section, when it can
/// still stop before the merge start; and, while not merged, when it can stop before the lane end
/// or will surely merge by then (past merge_by with the RSS gaps to every vehicle).
dmdp::TerminalSet terminal_set(const scenario::Scenario& s, double ego_l_m,
                               const std::vector<PredictedVehicle>& vehicles, bool merged,
                               double continuation_s);

/// The safe model's problem for the ego at `ego` at time t_s.
dmdp::Problem make_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                           const std::vector<PredictedVehicle>& vehicles, bool merged, double t_s);

/// The same without the end-of-horizon condition (the relaxed problem of the graded fallback).
dmdp::Problem make_relaxed_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                                   const std::vector<PredictedVehicle>& vehicles, bool merged);

/// The paper's problem: the zones as given, no wall, no end-of-horizon condition.
dmdp::Problem make_paper_problem(const scenario::Scenario& s, const EgoKinematics& ego,
                                 const std::vector<PredictedVehicle>& vehicles, bool merged);

/// The problem the scenario's model asks at t = 0 from the initial state (the plan command).
dmdp::Problem initial_problem(const scenario::Scenario& s);

}  // namespace merge::sim
