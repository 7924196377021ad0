#pragma once
// The DMDP speed planner: plan(problem, params) -> PlanResult.
//
//   merge::dmdp::LatticeParams params;            // defaults: dt 0.5 s, dj 0.5 m/s^3, ...
//   merge::dmdp::Problem problem;
//   problem.ego = {0.0, 22.0, 0.0};               // a, v, l
//   problem.speed_limit = SpeedLimit::constant(27.8);
//   problem.obstacles.push_back(predict_constant_speed(40, 22.2, {}, params.dt_s,
//                                                      params.horizon_steps));
//   merge::dmdp::Planner planner;                 // keeps threads and buffers between plans
//   PlanResult r = planner.plan(problem, params);
//   if (r.feasible()) use(r.jerk_mps3.front());
#include <cstdint>
#include <memory>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/result.hpp"

namespace merge::dmdp {

struct PlanOptions {
  bool keep_values = false;  // move the value table into PlanResult::values (for figures)
  bool extract_plan = true;  // compute the greedy jerk sequence and trajectory
};

/// The size of a problem before any value is allocated.
struct StateEstimate {
  Status status;                 // kOverMemoryBudget when bytes > budget
  std::int64_t states = 0;       // states of the reachable lattice: the exact count of the
                                 // stored hull, or an upper bound when !states_exact
  bool states_exact = true;      // false: refused before the reachable set was counted (its row
                                 // index alone was over the budget); states is then a bound
  std::int64_t rows = 0;         // (k, i_g, i_v) rows
  std::size_t bytes = 0;         // [bytes] memory the plan needs
  std::size_t budget_bytes = 0;  // [bytes] the limit it was compared with
};

class Planner {
 public:
  Planner();
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Validates, estimates, sweeps and extracts. Never throws for bad input: see status.
  PlanResult plan(const Problem& problem, const LatticeParams& params,
                  const PlanOptions& options = {});

  /// Runs only the validation and the reachable-set pass: states and memory, nothing allocated
  /// for values. A refused estimate has status kOverMemoryBudget naming the estimate and limit.
  StateEstimate estimate(const Problem& problem, const LatticeParams& params);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: a fresh Planner per call.
PlanResult plan(const Problem& problem, const LatticeParams& params,
                const PlanOptions& options = {});

}  // namespace merge::dmdp
