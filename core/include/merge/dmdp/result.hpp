#pragma once
// The result of one plan.
#include <memory>
#include <vector>

#include "merge/dmdp/status.hpp"
#include "merge/dmdp/value_table.hpp"

namespace merge::dmdp {

enum class Feasibility {
  kFeasible,                 // V(initial) > 0: a collision-free, rule-abiding plan exists
  kInitialStateProhibited,   // the initial state is inside a prohibited zone or above v_max(l)
  kNoSafeSequence,           // every action sequence ends in a prohibited (or dead-end) state
  kNotRun,                   // the request was refused (see PlanResult::status)
};
const char* to_string(Feasibility f);

struct TrajectoryPoint {
  double t_s = 0;     // [s] time since the plan's start
  double a_mps2 = 0;  // [m/s^2]
  double v_mps = 0;   // [m/s]
  double l_m = 0;     // [m]
  double j_mps3 = 0;  // [m/s^3] jerk applied from this point to the next (0 at the last point)
};

struct PlanStats {
  std::int64_t states = 0;              // states that received a value
  std::int64_t state_action_pairs = 0;  // available (state, action) pairs evaluated
  std::int64_t rows = 0;                // (k, i_g, i_v) rows
  std::size_t bytes = 0;                // [bytes] memory of the value arrays and rows (the
                                        // planner keeps up to 50 % more for the next plans)
  double forward_ms = 0;                // [ms] reachable-set pass
  double sweep_ms = 0;                  // [ms] backward value sweep
  double extract_ms = 0;                // [ms] greedy plan extraction
  double total_ms = 0;                  // [ms] whole plan call
};

struct PlanResult {
  Status status;                             // not ok: refused, nothing computed
  Feasibility feasibility = Feasibility::kNotRun;
  double value = 0;                          // V(initial state); 0 when not feasible
  std::vector<double> jerk_mps3;             // the greedy action sequence
  std::vector<TrajectoryPoint> trajectory;   // jerk_mps3.size() + 1 points, from the start
  bool truncated = false;                    // thinning only: the greedy plan met a zero value
  PlanStats stats;
  std::shared_ptr<const ValueTable> values;  // set when PlanOptions::keep_values

  bool feasible() const { return feasibility == Feasibility::kFeasible; }
};

}  // namespace merge::dmdp
