#pragma once
// Merge Studio's DMDP speed planner: the whole public API, in reading order.
#include "merge/dmdp/status.hpp"          // ErrorCode, Status
#include "merge/dmdp/lattice_params.hpp"  // LatticeParams, Thinning, Origin, validate
#include "merge/dmdp/problem.hpp"         // EgoState, SpeedLimit, ZoneBounds, Obstacle, Problem
#include "merge/dmdp/lattice.hpp"         // LatticeIndex, LatticeFrame (reading a ValueTable)
#include "merge/dmdp/value_table.hpp"     // ValueTable (values kept for figures)
#include "merge/dmdp/result.hpp"          // PlanResult, TrajectoryPoint, PlanStats, Feasibility
#include "merge/dmdp/planner.hpp"         // Planner, plan, PlanOptions, StateEstimate
#include "merge/dmdp/naive_sweep.hpp"     // naive_sweep: the unoptimised reference sweep
