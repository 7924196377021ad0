#pragma once
// The lattice's transition and index ranges (docs/model.md §1; internal to the planner, the
// tests may include it).
#include <cstdint>

#include "merge/dmdp/lattice.hpp"

namespace merge::dmdp {

/// f(s, i_j): the exact integration of constant jerk i_j*dj over one step, on the integers.
inline LatticeIndex transition(const LatticeIndex& s, int i_j) {
  return {s.k + 1, s.g + i_j, s.v + 2 * std::int64_t{s.g} + i_j,
          s.l + 3 * s.v + 3 * std::int64_t{s.g} + i_j};
}

/// Integer index ranges allowed by |a| <= a_max and 0 <= v <= v_cap (inclusive, with a
/// tolerance of 1e-9 quanta so that bounds that are exact multiples are kept).
struct IndexRange {
  std::int64_t lo = 0, hi = -1;
  bool contains(std::int64_t i) const { return i >= lo && i <= hi; }
  bool empty() const { return lo > hi; }
};
IndexRange accel_range(const LatticeFrame& frame, double a_max_mps2);
IndexRange speed_range(const LatticeFrame& frame, int k, double v_cap_mps);

/// floor(d / m + 1/2) for m >= 1: the nearest cell of position index d on cells of m quanta.
inline std::int64_t nearest_cell(std::int64_t d, std::int64_t m) {
  const std::int64_t n = 2 * d + m, q = 2 * m;
  return n >= 0 ? n / q : -((-n + q - 1) / q);
}

}  // namespace merge::dmdp
