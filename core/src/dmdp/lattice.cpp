#include "merge/dmdp/lattice.hpp"

#include <algorithm>
#include <cmath>

#include "quanta.hpp"
#include "transition.hpp"

namespace merge::dmdp {
namespace {

// Integer range of i with lo_value <= base + i*q <= hi_value, tolerant by 1e-9 quanta.
IndexRange range_of(double base, double q, double lo_value, double hi_value) {
  constexpr double kTol = 1e-9;
  constexpr double kLimit = 4e18;
  const double lo = std::ceil((lo_value - base) / q - kTol);
  const double hi = std::floor((hi_value - base) / q + kTol);
  IndexRange r;
  r.lo = static_cast<std::int64_t>(std::clamp(lo, -kLimit, kLimit));
  r.hi = static_cast<std::int64_t>(std::clamp(hi, -kLimit, kLimit));
  return r;
}

}  // namespace

LatticeFrame LatticeFrame::make(const LatticeParams& params, const EgoState& ego) {
  const Quanta q = quanta_of(params);
  LatticeFrame f;
  f.dt_s = params.dt_s;
  f.qa_mps2 = q.qa_mps2;
  f.qv_mps = q.qv_mps;
  f.ql_m = q.ql_m;
  if (params.origin == Origin::kAnchored) {
    f.a0_mps2 = ego.a_mps2;
    f.v0_mps = ego.v_mps;
    f.l0_m = ego.l_m;
    f.initial = {0, 0, 0, 0};
  } else {
    f.initial.k = 0;
    f.initial.g = static_cast<int>(std::lround(ego.a_mps2 / q.qa_mps2));
    f.initial.v = std::llround(ego.v_mps / q.qv_mps);
    f.initial.l = std::llround(ego.l_m / q.ql_m);
  }
  return f;
}

IndexRange accel_range(const LatticeFrame& frame, double a_max_mps2) {
  return range_of(frame.a0_mps2, frame.qa_mps2, -a_max_mps2, a_max_mps2);
}

IndexRange speed_range(const LatticeFrame& frame, int k, double v_cap_mps) {
  const double t = frame.time(k);
  return range_of(frame.v0_mps + frame.a0_mps2 * t, frame.qv_mps, 0.0, v_cap_mps);
}

}  // namespace merge::dmdp
