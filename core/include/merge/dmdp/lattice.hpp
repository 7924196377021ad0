#pragma once
// The exact integer lattice of (time, acceleration, speed, position) (docs/model.md §1): a
// state's indices and their physical values, as the kept value table (value_table.hpp) gives
// them. State s = (k, i_g, i_v, i_l): t = k*dt, and
//   a = a_base + i_g*qa,  v = v_base(k) + i_v*qv,  l = l_base(k) + i_l*ql.
// Anchored origin: a_base = a0, v_base(k) = v0 + a0*t, l_base(k) = l0 + v0*t + a0*t^2/2 and the
// initial indices are 0 (free motion of the initial state plus lattice offsets).
// Global origin: all bases are 0 and the initial indices are the rounded initial state.
#include <cstdint>

#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"

namespace merge::dmdp {

struct LatticeIndex {
  int k = 0;          // time step
  int g = 0;          // acceleration index i_g
  std::int64_t v = 0; // speed index i_v
  std::int64_t l = 0; // position index i_l (in position quanta, not cells)
  bool operator==(const LatticeIndex&) const = default;
};

/// Maps lattice indices to physical values for one plan.
struct LatticeFrame {
  double dt_s = 0, qa_mps2 = 0, qv_mps = 0, ql_m = 0;
  double a0_mps2 = 0, v0_mps = 0, l0_m = 0;  // the bases' free motion (0 for a global origin)
  LatticeIndex initial;                      // the initial state's indices

  static LatticeFrame make(const LatticeParams& params, const EgoState& ego);

  double time(int k) const { return k * dt_s; }
  double accel(int g) const { return a0_mps2 + g * qa_mps2; }
  double speed(int k, std::int64_t v) const {
    const double t = time(k);
    return (v0_mps + a0_mps2 * t) + static_cast<double>(v) * qv_mps;
  }
  double position(int k, std::int64_t l) const {
    const double t = time(k);
    return (l0_m + v0_mps * t + 0.5 * a0_mps2 * t * t) + static_cast<double>(l) * ql_m;
  }
};

}  // namespace merge::dmdp
