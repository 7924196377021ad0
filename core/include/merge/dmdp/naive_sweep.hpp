#pragma once
// The naive value sweep, for benchmarks and cross-checks: every state of the lattice's bounding
// box gets a value, reachable or not (the computation the paper's reachability limit avoids).
// Scalar code, one thread, two layers in memory. Same model, same reward functions: on the
// states the planner stores, both give the same values, bit for bit.
//
// The box at every layer k: all i_g with |a| <= a_max, all i_v with 0 <= v <= v_cap, and all
// positions in [l0 - 1 m, l0 + v_cap * horizon + 1 m] (l0 the initial position), as position
// indices (stride 1) on the exact lattice, or as cells of the thinning factor.
#include <cstdint>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/status.hpp"

namespace merge::dmdp {

struct NaiveResult {
  Status status;                        // kOverMemoryBudget if two layers do not fit
  double value = 0;                     // V(initial state)
  std::int64_t states = 0;              // states evaluated (all layers)
  std::int64_t state_action_pairs = 0;  // available (state, action) pairs evaluated
  std::size_t bytes = 0;                // [bytes] the two layers
  double time_ms = 0;                   // [ms]
};

/// V(initial) by the naive sweep. params.threads is ignored (one thread).
NaiveResult naive_sweep(const Problem& problem, const LatticeParams& params);

}  // namespace merge::dmdp
