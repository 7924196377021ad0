#include "merge/dmdp/naive_sweep.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "engine.hpp"
#include "rewards.hpp"
#include "transition.hpp"

namespace merge::dmdp {
namespace {

// Where the states of one layer of the box are: (g, v, cell) for every allowed acceleration index
// g (g_off from the lowest), speed index v in s and cell in c, one after the other.
struct BoxLayout {
  IndexRange s, c;

  std::int64_t index(std::int64_t g_off, std::int64_t v, std::int64_t cell) const {
    const std::int64_t nv = s.hi - s.lo + 1, nc = c.hi - c.lo + 1;
    return (g_off * nv + (v - s.lo)) * nc + (cell - c.lo);
  }
  bool contains(std::int64_t v, std::int64_t cell) const { return s.contains(v) && c.contains(cell); }
};

// One layer of the box and the values of its states.
struct Box : BoxLayout {
  std::vector<double> V, W;

  // The box of `accels` acceleration indices, speeds s and cells c, every value 0.
  void reset(IndexRange speeds, IndexRange cells, std::int64_t accels) {
    s = speeds;
    c = cells;
    const std::int64_t nv = std::max<std::int64_t>(0, s.hi - s.lo + 1);
    const std::int64_t nc = c.hi - c.lo + 1;
    V.assign(static_cast<std::size_t>(accels * nv * nc), 0.0);
    W.assign(V.size(), 0.0);
  }
};

// The acceleration indices of the box.
std::int64_t box_accels(const detail::PlanContext& ctx) { return ctx.accel.hi - ctx.accel.lo + 1; }

// The box's cells at layer k: the positions [l0 - 1 m, l0 + v_cap * horizon + 1 m].
IndexRange box_cells(const detail::PlanContext& ctx, int k) {
  const LatticeParams& params = ctx.params;
  const double l_lo = ctx.problem->ego.l_m - 1.0;
  const double l_hi = ctx.problem->ego.l_m + params.v_cap_mps * (params.horizon_steps * params.dt_s) + 1.0;
  const double base = ctx.frame.position(k, 0);
  const double cell_m = ctx.frame.ql_m * static_cast<double>(ctx.quanta.thinning);
  IndexRange r;
  r.lo = static_cast<std::int64_t>(std::floor((l_lo - base) / cell_m));
  r.hi = static_cast<std::int64_t>(std::ceil((l_hi - base) / cell_m));
  return r;
}

// [bytes] V and W of the two largest layers of the box.
double two_layer_bytes(const detail::PlanContext& ctx) {
  std::int64_t widest = 0;
  for (int k = 0; k <= ctx.params.horizon_steps; ++k) {
    const IndexRange s = ctx.speed[static_cast<std::size_t>(k)], c = box_cells(ctx, k);
    widest = std::max(widest, std::max<std::int64_t>(0, s.hi - s.lo + 1) * (c.hi - c.lo + 1));
  }
  return 2.0 * static_cast<double>(box_accels(ctx)) * static_cast<double>(widest) * 2 * sizeof(double);
}

Status over_memory_budget(double bytes, std::size_t budget_bytes) {
  std::ostringstream os;
  os << "the naive box needs " << bytes / 1048576.0 << " MiB for two layers, over the budget of "
     << static_cast<double>(budget_bytes) / 1048576.0 << " MiB";
  return Status::Error(ErrorCode::kOverMemoryBudget, os.str());
}

// What the actions of one layer's states read: the next layer's box, the allowed accelerations
// and the rewards. Held by value, with the arrays' addresses, so that the compiler keeps them in
// registers over the layer (through references, any store to the layer's values could have
// changed them for all it knows, and it would reload them at every state).
struct Successors {
  BoxLayout box;
  const double* V;
  const double* W;
  IndexRange accel;
  const double* action_reward;  // r_a(ij * dj) at ij + n_j
  double gamma;
  int n_j;
  std::int64_t m;  // cells of m position quanta (1: exact)

  Successors(const detail::PlanContext& ctx, const Box& next)
      : box{next.s, next.c}, V(next.V.data()), W(next.W.data()), accel(ctx.accel),
        action_reward(ctx.action_reward.data()), gamma(ctx.params.gamma), n_j(ctx.quanta.n_j),
        m(ctx.quanta.thinning) {}

  // The best Q of state (g, v, cell c) over the actions whose successor speed and acceleration
  // are allowed (added to `pairs`), 0 through a successor outside the box.
  double best_action_value(int g, std::int64_t v, std::int64_t c, std::int64_t& pairs) const {
    double best = 0.0;
    for (int ij = -n_j; ij <= n_j; ++ij) {
      const int g2 = g + ij;
      const std::int64_t v2 = v + 2 * std::int64_t{g} + ij;
      if (!accel.contains(g2) || !box.s.contains(v2)) continue;
      ++pairs;
      const std::int64_t d = 3 * v + 3 * std::int64_t{g} + ij;
      const std::int64_t c2 = m == 1 ? c + d : c + nearest_cell(d, m);
      if (!box.contains(v2, c2)) continue;  // outside the box: no value
      const auto i2 = static_cast<std::size_t>(box.index(g2 - accel.lo, v2, c2));
      const double q = action_reward[static_cast<std::size_t>(ij + n_j)] * W[i2] + gamma * V[i2];
      best = best > q ? best : q;
    }
    return best;
  }
};

// V and W of every state of layer k's box `cur`, from the box of layer k + 1 (`next`, unused at
// k = n_t); adds the states and pairs to `out`. The frame and the counts are locals, for the
// reason given at Successors.
void sweep_box(const detail::PlanContext& ctx, int k, const Box& next, Box& cur, NaiveResult& out) {
  const LatticeFrame f = ctx.frame;
  const bool terminal = k == ctx.params.horizon_steps;
  const double gamma = ctx.params.gamma, j_max_mps3 = ctx.params.j_max_mps3;
  const std::int64_t m = ctx.quanta.thinning, ng = box_accels(ctx);
  const Successors successors(ctx, next);
  std::int64_t states = 0, pairs = 0;
  for (std::int64_t go = 0; go < ng; ++go) {
    const int g = static_cast<int>(ctx.accel.lo + go);
    const double fa = accel_factor(f.accel(g), ctx.accel_norm);
    for (std::int64_t v = cur.s.lo; v <= cur.s.hi; ++v) {
      const double speed = f.speed(k, v);
      for (std::int64_t c = cur.c.lo; c <= cur.c.hi; ++c) {
        ++states;
        const double l = f.position(k, c * m);
        const detail::CellInfo info = detail::cell_info(ctx, k, l);
        if (info.zone || speed > info.vmax_mps) continue;  // prohibited: V = W = 0
        const double rs = state_reward(fa, speed_factor(speed, info.vmax_mps));
        double best = 0.0;
        if (terminal) {
          const double settled = settled_speed(f.accel(g), speed, j_max_mps3);
          if (ctx.problem->terminal.excludes(l, settled)) continue;  // prohibited
          best = rs * (1.0 / (1.0 - gamma));
        } else {
          best = successors.best_action_value(g, v, c, pairs);
        }
        const auto i = static_cast<std::size_t>(cur.index(go, v, c));
        cur.V[i] = best;
        cur.W[i] = best > 0.0 ? info.att * rs : 0.0;
      }
    }
  }
  out.states += states;
  out.state_action_pairs += pairs;
}

// V of the initial state from the box of layer 0 (0 outside it).
double initial_value(const detail::PlanContext& ctx, const Box& layer0) {
  const LatticeIndex& s0 = ctx.frame.initial;
  const std::int64_t m = ctx.quanta.thinning;
  const std::int64_t c0 = m == 1 ? s0.l : nearest_cell(s0.l, m);
  if (!ctx.accel.contains(s0.g) || !layer0.contains(s0.v, c0)) return 0.0;
  return layer0.V[static_cast<std::size_t>(layer0.index(s0.g - ctx.accel.lo, s0.v, c0))];
}

}  // namespace

NaiveResult naive_sweep(const Problem& problem, const LatticeParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  NaiveResult out;
  out.status = validate(params);
  if (out.status.ok()) out.status = validate(problem, params.horizon_steps, params.v_cap_mps);
  if (!out.status.ok()) return out;
  const detail::PlanContext ctx = detail::make_context(problem, params);
  const double bytes = two_layer_bytes(ctx);
  out.bytes = static_cast<std::size_t>(std::min(bytes, 1e18));
  if (bytes > static_cast<double>(params.memory_budget_bytes)) {
    out.status = over_memory_budget(bytes, params.memory_budget_bytes);
    return out;
  }
  Box next, cur;
  for (int k = params.horizon_steps; k >= 0; --k) {
    cur.reset(ctx.speed[static_cast<std::size_t>(k)], box_cells(ctx, k), box_accels(ctx));
    sweep_box(ctx, k, next, cur, out);
    std::swap(cur, next);
  }
  out.value = initial_value(ctx, next);  // `next` now holds layer 0
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace merge::dmdp
