#include "merge/dmdp/naive_sweep.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "engine.hpp"
#include "merge/dmdp/rewards.hpp"

namespace merge::dmdp {

NaiveResult naive_sweep(const Problem& problem, const LatticeParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  NaiveResult out;
  out.status = validate(params);
  if (out.status.ok()) out.status = validate(problem, params.horizon_steps, params.v_cap_mps);
  if (!out.status.ok()) return out;
  const detail::PlanContext ctx = detail::make_context(problem, params);
  const LatticeFrame& f = ctx.frame;
  const int n_t = params.horizon_steps, n_j = ctx.quanta.n_j;
  const std::int64_t m = ctx.quanta.thinning;  // cells of m position quanta (1: exact)
  const double gamma = params.gamma;

  // The box, per layer, as index ranges.
  const double l_lo = problem.ego.l_m - 1.0;
  const double l_hi = problem.ego.l_m + params.v_cap_mps * (n_t * params.dt_s) + 1.0;
  auto cell_range = [&](int k) {
    const double base = f.position(k, 0);
    IndexRange r;
    r.lo = static_cast<std::int64_t>(std::floor((l_lo - base) / (f.ql_m * static_cast<double>(m))));
    r.hi = static_cast<std::int64_t>(std::ceil((l_hi - base) / (f.ql_m * static_cast<double>(m))));
    return r;
  };
  const std::int64_t ng = ctx.accel.hi - ctx.accel.lo + 1;
  std::int64_t widest = 0;
  for (int k = 0; k <= n_t; ++k) {
    const IndexRange s = ctx.speed[static_cast<std::size_t>(k)], c = cell_range(k);
    widest = std::max(widest, std::max<std::int64_t>(0, s.hi - s.lo + 1) * (c.hi - c.lo + 1));
  }
  const double bytes = 2.0 * static_cast<double>(ng) * static_cast<double>(widest) * 2 * sizeof(double);
  out.bytes = static_cast<std::size_t>(std::min(bytes, 1e18));
  if (bytes > static_cast<double>(params.memory_budget_bytes)) {
    std::ostringstream os;
    os << "the naive box needs " << bytes / 1048576.0 << " MiB for two layers, over the budget of "
       << static_cast<double>(params.memory_budget_bytes) / 1048576.0 << " MiB";
    out.status = Status::Error(ErrorCode::kOverMemoryBudget, os.str());
    return out;
  }

  struct Box {
    IndexRange s, c;
    std::vector<double> V, W;
    std::int64_t index(std::int64_t g_off, std::int64_t v, std::int64_t cell) const {
      const std::int64_t nv = s.hi - s.lo + 1, nc = c.hi - c.lo + 1;
      return (g_off * nv + (v - s.lo)) * nc + (cell - c.lo);
    }
    bool contains(std::int64_t v, std::int64_t cell) const { return s.contains(v) && c.contains(cell); }
  };
  Box next, cur;
  for (int k = n_t; k >= 0; --k) {
    cur.s = ctx.speed[static_cast<std::size_t>(k)];
    cur.c = cell_range(k);
    const std::int64_t nv = std::max<std::int64_t>(0, cur.s.hi - cur.s.lo + 1);
    const std::int64_t nc = cur.c.hi - cur.c.lo + 1;
    cur.V.assign(static_cast<std::size_t>(ng * nv * nc), 0.0);
    cur.W.assign(cur.V.size(), 0.0);
    for (std::int64_t go = 0; go < ng; ++go) {
      const int g = static_cast<int>(ctx.accel.lo + go);
      const double fa = accel_factor(f.accel(g), ctx.accel_norm);
      for (std::int64_t v = cur.s.lo; v <= cur.s.hi; ++v) {
        const double speed = f.speed(k, v);
        for (std::int64_t c = cur.c.lo; c <= cur.c.hi; ++c) {
          ++out.states;
          const double l = f.position(k, c * m);
          const detail::CellInfo info = detail::cell_info(ctx, k, l);
          if (info.zone || speed > info.vmax_mps) continue;  // prohibited: V = W = 0
          const double rs = state_reward(fa, speed_factor(speed, info.vmax_mps));
          double best = 0.0;
          if (k == n_t) {
            const double settled = settled_speed(f.accel(g), speed, params.j_max_mps3);
            if (problem.terminal.excludes(l, settled)) continue;  // prohibited
            best = rs * (1.0 / (1.0 - gamma));
          } else {
            for (int ij = -n_j; ij <= n_j; ++ij) {
              const int g2 = g + ij;
              const std::int64_t v2 = v + 2 * std::int64_t{g} + ij;
              if (!ctx.accel.contains(g2) || !next.s.contains(v2)) continue;
              ++out.state_action_pairs;
              const std::int64_t d = 3 * v + 3 * std::int64_t{g} + ij;
              const std::int64_t c2 = m == 1 ? c + d : c + nearest_cell(d, m);
              if (!next.contains(v2, c2)) continue;  // outside the box: no value
              const auto i2 = static_cast<std::size_t>(next.index(g2 - ctx.accel.lo, v2, c2));
              const double q = ctx.action_reward[static_cast<std::size_t>(ij + n_j)] * next.W[i2] +
                               gamma * next.V[i2];
              best = best > q ? best : q;
            }
          }
          const auto i = static_cast<std::size_t>(cur.index(go, v, c));
          cur.V[i] = best;
          cur.W[i] = best > 0.0 ? info.att * rs : 0.0;
        }
      }
    }
    std::swap(cur, next);
  }
  // `next` now holds layer 0.
  const LatticeIndex& s0 = f.initial;
  const std::int64_t c0 = m == 1 ? s0.l : nearest_cell(s0.l, m);
  if (ctx.accel.contains(s0.g) && next.contains(s0.v, c0))
    out.value = next.V[static_cast<std::size_t>(next.index(s0.g - ctx.accel.lo, s0.v, c0))];
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace merge::dmdp
