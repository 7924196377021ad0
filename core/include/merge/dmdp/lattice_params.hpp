#pragma once
// The parameters of the DMDP lattice and of its computation (docs/model.md §1 and §4).
#include <cstddef>
#include <cstdint>

#include "merge/dmdp/status.hpp"

namespace merge::dmdp {

inline constexpr int kMaxHorizonSteps = 100000;  // a sanity bound; memory is checked separately
inline constexpr int kMaxThreads = 256;

/// Position thinning (docs/model.md §4.3). Acceleration and speed always stay exact; positions
/// are stored on cells of `factor` position quanta. factor 1 is the exact lattice.
/// If cell_m > 0 it takes precedence: factor = max(1, round(cell_m / ql)).
struct Thinning {
  int factor = 1;       // [position quanta per cell], >= 1
  double cell_m = 0.0;  // [m], 0 = use factor; otherwise the wanted cell size
};

/// Where the lattice origin sits.
enum class Origin {
  kAnchored,  // at the exact initial state (default; keeps closed-loop re-planning exact)
  kGlobal,    // at a = v = l = 0: the initial state is rounded to the nearest lattice point.
              // Provided for comparison and tests. In closed loop with a control period much
              // shorter than dt it can freeze the acceleration (a 0.1 s period changes a by less
              // than half a quantum, so rounding may return the same lattice acceleration).
};

struct LatticeParams {
  double dt_s = 0.5;         // [s] time step, > 0
  double dj_mps3 = 0.5;      // [m/s^3] jerk step, > 0
  double j_max_mps3 = 2.0;   // [m/s^3] largest |jerk|, >= dj; n_j = floor(j_max/dj)
  double a_max_mps2 = 2.0;   // [m/s^2] largest |acceleration|, >= dj*dt; n_g = floor(a_max/qa)
  double v_cap_mps = 35.0;   // [m/s] largest speed, > 0 (speeds are also >= 0)
  int horizon_steps = 20;    // [steps] n_t, 1 .. kMaxHorizonSteps (horizon = n_t * dt)
  double gamma = 0.95;       // [-] decay, 0 < gamma < 1
  Thinning thinning{};       // position thinning; factor 1 = exact lattice
  int threads = 1;           // worker threads of the sweep, 1 = serial, 1 .. kMaxThreads
  std::size_t memory_budget_bytes = std::size_t{2} << 30;  // [bytes] refuse larger lattices
  Origin origin = Origin::kAnchored;
};

/// Checks every parameter; the first violated rule is returned with its own code.
Status validate(const LatticeParams& params);

/// True when a and b are equal field by field, numbers bit for bit, except `threads`, which does
/// not change a plan's result (docs/model.md §4.4).
bool identical(const LatticeParams& a, const LatticeParams& b);

}  // namespace merge::dmdp
