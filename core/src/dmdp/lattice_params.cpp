#include "merge/dmdp/lattice_params.hpp"

#include <bit>
#include <cmath>
#include <sstream>
#include "quanta.hpp"

namespace merge::dmdp {
namespace {

std::string describe(const char* field, double value, const char* rule) {
  std::ostringstream os;
  os.precision(17);
  os << field << " = " << value << ": " << rule;
  return os.str();
}

// floor(x + tol) for ratios that should be exact integers when the user chose multiples.
int floor_ratio(double x) { return static_cast<int>(std::floor(x + 1e-9)); }

}  // namespace

Status validate(const LatticeParams& p) {
  using E = ErrorCode;
  if (!std::isfinite(p.dt_s) || p.dt_s <= 0)
    return Status::Error(E::kInvalidTimeStep, describe("dt_s", p.dt_s, "must be finite and > 0"));
  if (!std::isfinite(p.dj_mps3) || p.dj_mps3 <= 0)
    return Status::Error(E::kInvalidJerkStep,
                         describe("dj_mps3", p.dj_mps3, "must be finite and > 0"));
  if (!std::isfinite(p.j_max_mps3) || p.j_max_mps3 + 1e-12 < p.dj_mps3)
    return Status::Error(E::kJerkLimitBelowStep,
                         describe("j_max_mps3", p.j_max_mps3,
                                  ("must be finite and >= dj_mps3 = " +
                                   std::to_string(p.dj_mps3)).c_str()));
  const double qa = p.dj_mps3 * p.dt_s;
  if (!std::isfinite(p.a_max_mps2) || p.a_max_mps2 + 1e-12 < qa)
    return Status::Error(E::kAccelLimitBelowQuantum,
                         describe("a_max_mps2", p.a_max_mps2,
                                  ("must be finite and >= the acceleration quantum dj*dt = " +
                                   std::to_string(qa)).c_str()));
  if (!std::isfinite(p.v_cap_mps) || p.v_cap_mps <= 0)
    return Status::Error(E::kInvalidSpeedCap,
                         describe("v_cap_mps", p.v_cap_mps, "must be finite and > 0"));
  if (p.horizon_steps < 1 || p.horizon_steps > kMaxHorizonSteps)
    return Status::Error(E::kInvalidHorizon,
                         describe("horizon_steps", p.horizon_steps,
                                  ("must be in [1, " + std::to_string(kMaxHorizonSteps) + "]")
                                      .c_str()));
  if (!(p.gamma > 0 && p.gamma < 1))
    return Status::Error(E::kInvalidGamma, describe("gamma", p.gamma, "must be in (0, 1)"));
  if (p.thinning.factor < 1)
    return Status::Error(E::kInvalidThinning,
                         describe("thinning.factor", p.thinning.factor, "must be >= 1"));
  if (!std::isfinite(p.thinning.cell_m) || p.thinning.cell_m < 0)
    return Status::Error(E::kInvalidThinning,
                         describe("thinning.cell_m", p.thinning.cell_m,
                                  "must be finite and >= 0 (0 = use the factor)"));
  if (p.thinning.cell_m > 0 && p.thinning.cell_m / (p.dj_mps3 * p.dt_s * p.dt_s * p.dt_s / 6) > 1e9)
    return Status::Error(E::kInvalidThinning,
                         describe("thinning.cell_m", p.thinning.cell_m,
                                  "is more than 1e9 position quanta"));
  if (p.threads < 1 || p.threads > kMaxThreads)
    return Status::Error(E::kInvalidThreads,
                         describe("threads", p.threads,
                                  ("must be in [1, " + std::to_string(kMaxThreads) + "]").c_str()));
  if (p.memory_budget_bytes == 0)
    return Status::Error(E::kInvalidMemoryBudget,
                         describe("memory_budget_bytes", 0, "must be > 0"));
  return Status::Ok();
}

Quanta quanta_of(const LatticeParams& p) {
  Quanta q;
  q.qa_mps2 = p.dj_mps3 * p.dt_s;
  q.qv_mps = p.dj_mps3 * p.dt_s * p.dt_s / 2;
  q.ql_m = p.dj_mps3 * p.dt_s * p.dt_s * p.dt_s / 6;
  q.n_j = floor_ratio(p.j_max_mps3 / p.dj_mps3);
  q.n_g = floor_ratio(p.a_max_mps2 / q.qa_mps2);
  q.thinning = p.thinning.factor;
  if (p.thinning.cell_m > 0) {
    q.thinning = std::max(1, static_cast<int>(std::lround(p.thinning.cell_m / q.ql_m)));
  }
  return q;
}

bool identical(const LatticeParams& a, const LatticeParams& b) {
  auto same = [](double x, double y) {
    return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
  };
  return same(a.dt_s, b.dt_s) && same(a.dj_mps3, b.dj_mps3) && same(a.j_max_mps3, b.j_max_mps3) &&
         same(a.a_max_mps2, b.a_max_mps2) && same(a.v_cap_mps, b.v_cap_mps) &&
         a.horizon_steps == b.horizon_steps && same(a.gamma, b.gamma) &&
         a.thinning.factor == b.thinning.factor && same(a.thinning.cell_m, b.thinning.cell_m) &&
         a.memory_budget_bytes == b.memory_budget_bytes && a.origin == b.origin;
}

}  // namespace merge::dmdp
