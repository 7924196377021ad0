// The greedy policy pi(s) = argmax_a Q(s, a) followed from the exact initial state. Ties (exactly
// equal Q) go to the smaller |j|, then to the negative jerk: actions are tried in the order
// 0, -1, +1, -2, +2, ... and only a strictly larger Q replaces the best.
// The path is followed on exact position indices; with thinning, V of a successor is read at its
// nearest stored cell while its own reward and prohibition are computed at its exact position.
#include <chrono>

#include "engine.hpp"
#include "rewards.hpp"
#include "transition.hpp"

namespace merge::dmdp::detail {
namespace {

double stored_value(const WorkLayer& L, int g, std::int64_t v, std::int64_t cell) {
  const RowSpan* r = L.row(g, v);
  if (r == nullptr || r->empty() || cell < r->lo || cell > r->hi) return 0.0;
  return L.value_at(*r, cell);
}

}  // namespace

void extract_plan(const PlanContext& ctx, const std::vector<WorkLayer>& layers, PlanResult& out) {
  const int n_t = ctx.params.horizon_steps;
  const int n_j = ctx.quanta.n_j;
  const LatticeFrame& f = ctx.frame;
  LatticeIndex s = f.initial;
  std::vector<int> actions;
  for (int k = 0; k < n_t; ++k) {
    const IndexRange& S = ctx.speed[static_cast<std::size_t>(k) + 1];
    const WorkLayer& N = layers[static_cast<std::size_t>(k) + 1];
    double best_q = -1.0;
    int best_j = 0;
    for (int step = 0; step <= 2 * n_j; ++step) {
      const int ij = (step % 2 == 1) ? -(step + 1) / 2 : step / 2;  // 0, -1, 1, -2, 2, ...
      const LatticeIndex s2 = transition(s, ij);
      if (!ctx.accel.contains(s2.g) || !S.contains(s2.v)) continue;
      double q = 0.0;
      const double l2 = f.position(s2.k, s2.l);
      const double v2 = f.speed(s2.k, s2.v);
      const CellInfo info = cell_info(ctx, s2.k, l2);
      if (!info.zone && !(v2 > info.vmax_mps)) {
        const double value = stored_value(N, s2.g, s2.v, ctx.cell_of(s2.k, s2.g, s2.l));
        if (value > 0.0) {
          const double rs = state_reward(accel_factor(f.accel(s2.g), ctx.accel_norm),
                                         speed_factor(v2, info.vmax_mps));
          const double w = info.att * rs;
          q = ctx.action_reward[static_cast<std::size_t>(ij + n_j)] * w + ctx.params.gamma * value;
        }
      }
      if (q > best_q) {
        best_q = q;
        best_j = ij;
      }
    }
    if (!(best_q > 0.0)) {  // only with thinning: the approximate values ran out
      out.truncated = true;
      break;
    }
    actions.push_back(best_j);
    s = transition(s, best_j);
  }

  // The trajectory from the lattice indices: exact integration of the jerk sequence.
  out.jerk_mps3.clear();
  out.trajectory.clear();
  LatticeIndex p = f.initial;
  for (std::size_t i = 0; i <= actions.size(); ++i) {
    TrajectoryPoint tp;
    tp.t_s = f.time(p.k);
    tp.a_mps2 = f.accel(p.g);
    tp.v_mps = f.speed(p.k, p.v);
    tp.l_m = f.position(p.k, p.l);
    tp.j_mps3 = i < actions.size() ? actions[i] * ctx.params.dj_mps3 : 0.0;
    out.trajectory.push_back(tp);
    if (i < actions.size()) {
      out.jerk_mps3.push_back(tp.j_mps3);
      p = transition(p, actions[i]);
    }
  }
}

}  // namespace merge::dmdp::detail
