// The backward pass (model page, sections 2 and 3): V at k = n_t is r_s/(1-gamma) (0 where
// prohibited); below, V(s) = max over available actions of r_a(j)*W(s') + gamma*V(s'), where
// W(s') = att(s')*r_s(s') if V(s') > 0, else 0 (so Q = 0 through a zero-value successor), and
// V = 0 on prohibited states and where no action is available. A layer depends only on the next
// one, so its rows are computed in parallel; each row is written by exactly one thread and in
// the same order whatever the thread count, so the results do not depend on it.
//
// A row (k, g, v) and action j lead to the row (k+1, g+j, v+2g+j) with every cell shifted by the
// same amount (PlanContext::shift), so a row's Q values for one action are one contiguous,
// vectorised operation over a slice of the successor row (Eigen arrays).
// GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 max intrinsic
// (_mm512_undefined_pd) when Eigen vectorises max(); it is not about our data.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#include <algorithm>
#include <atomic>

#include "engine.hpp"
#include "merge/dmdp/rewards.hpp"

namespace merge::dmdp::detail {
namespace {

using ArrayMap = Eigen::Map<Eigen::ArrayXd>;
using ConstArrayMap = Eigen::Map<const Eigen::ArrayXd>;

// V and W of one row from its best Q values (prohibited cells get 0), with the speed factor of
// r_s reused while v_max(l) stays the same along the row (one exp per row on a flat limit).
void finish_row(const PlanContext& ctx, WorkLayer& L, const RowSpan& r, int g, std::int64_t v,
                const double* best, bool terminal) {
  const double speed = ctx.frame.speed(L.k, v);
  const double fa = accel_factor(ctx.frame.accel(g), ctx.accel_norm);
  const double to_terminal = 1.0 / (1.0 - ctx.params.gamma);
  // Table entry of cell c: (c*stride + residue - tab_min) / tab_step, a fixed step per cell.
  const std::int64_t t_step = ctx.stride / L.tab_step;
  std::int64_t t = (ctx.position_index(L.k, g, r.lo) - L.tab_min) / L.tab_step;
  double last_vmax = -1.0, fv = 0.0;
  for (std::int64_t c = r.lo; c <= r.hi; ++c, t += t_step) {
    const auto ci = static_cast<std::size_t>(t);
    const auto o = static_cast<std::size_t>(r.offset + (c - r.lo));
    const double vmax = L.vmax_mps[ci];
    if (L.zone[ci] != 0 || speed > vmax) {
      L.V[o] = 0.0;
      L.W[o] = 0.0;
      continue;
    }
    if (vmax != last_vmax) {
      fv = speed_factor(speed, vmax);
      last_vmax = vmax;
    }
    const double rs = state_reward(fa, fv);
    const double value = terminal ? rs * to_terminal : best[c - r.lo];
    L.V[o] = value;
    L.W[o] = value > 0.0 ? L.att[ci] * rs : 0.0;
  }
}

}  // namespace

std::int64_t value_sweep(const PlanContext& ctx, std::vector<WorkLayer>& layers, ThreadPool& pool) {
  const int n_t = ctx.params.horizon_steps;
  const int n_j = ctx.quanta.n_j;
  const double gamma = ctx.params.gamma;
  const int workers = pool.size();

  std::size_t longest = 1;
  for (const WorkLayer& L : layers)
    for (std::int64_t gi : L.rows)
      longest = std::max(longest, static_cast<std::size_t>(L.grid[static_cast<std::size_t>(gi)].size()));
  std::vector<Eigen::ArrayXd> best(static_cast<std::size_t>(workers), Eigen::ArrayXd(longest));
  std::vector<std::int64_t> pairs(static_cast<std::size_t>(workers) * 8, 0);  // padded counters

  for (int k = n_t; k >= 0; --k) {
    WorkLayer& L = layers[static_cast<std::size_t>(k)];
    if (L.rows.empty()) continue;
    const bool terminal = k == n_t;
    const WorkLayer* N = terminal ? nullptr : &layers[static_cast<std::size_t>(k) + 1];
    const IndexRange* S = terminal ? nullptr : &ctx.speed[static_cast<std::size_t>(k) + 1];
    auto job = [&](std::size_t begin, std::size_t end, int worker) {
      Eigen::ArrayXd& b = best[static_cast<std::size_t>(worker)];
      std::int64_t& count = pairs[static_cast<std::size_t>(worker) * 8];
      for (std::size_t i = begin; i < end; ++i) {
        const std::int64_t gi = L.rows[i];
        const RowSpan& r = L.grid[static_cast<std::size_t>(gi)];
        const int g = L.row_g(gi);
        const std::int64_t v = L.row_v(gi);
        const Eigen::Index n = static_cast<Eigen::Index>(r.size());
        if (!terminal) {
          b.head(n).setZero();
          for (int ij = -n_j; ij <= n_j; ++ij) {
            const int g2 = g + ij;
            const std::int64_t v2 = v + 2 * std::int64_t{g} + ij;
            if (!ctx.accel.contains(g2) || !S->contains(v2)) continue;  // not available
            count += n;
            const RowSpan* r2 = N->row(g2, v2);
            if (r2 == nullptr || r2->empty()) continue;  // every successor prohibited: Q = 0
            const std::int64_t off = ctx.shift(k, g, v, ij);
            const std::int64_t c0 = std::max(r.lo, r2->lo - off);
            const std::int64_t c1 = std::min(r.hi, r2->hi - off);
            if (c0 > c1) continue;
            const Eigen::Index len = static_cast<Eigen::Index>(c1 - c0 + 1);
            const std::int64_t src = r2->offset + (c0 + off - r2->lo);
            const ConstArrayMap w_next(N->W.data() + src, len);
            const ConstArrayMap v_next(N->V.data() + src, len);
            const double ra = ctx.action_reward[static_cast<std::size_t>(ij + n_j)];
            auto seg = b.segment(static_cast<Eigen::Index>(c0 - r.lo), len);
            seg = seg.max(ra * w_next + gamma * v_next);
          }
        }
        finish_row(ctx, L, r, g, v, b.data(), terminal);
      }
    };
    pool.parallel_for(L.rows.size(), 16, job);
  }
  std::int64_t total = 0;
  for (int w = 0; w < workers; ++w) total += pairs[static_cast<std::size_t>(w) * 8];
  return total;
}

}  // namespace merge::dmdp::detail
