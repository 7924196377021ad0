// The forward pass (docs/model.md §4.2: only states reachable from the initial state get
// values): for every time layer, the (i_g, i_v) rows reachable from the initial state and, per
// row, the hull [lo, hi] of reachable position cells. Prohibited cells at the two ends of a row
// are trimmed (they are terminal, value 0, and have no successors); a fully prohibited row is
// dropped. Prohibited cells inside a row stay (value 0).
#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "rewards.hpp"
#include "quanta.hpp"
#include "transition.hpp"

namespace merge::dmdp::detail {

PlanContext make_context(const Problem& problem, const LatticeParams& params) {
  PlanContext ctx;
  ctx.problem = &problem;
  ctx.params = params;
  ctx.quanta = quanta_of(params);
  ctx.frame = LatticeFrame::make(params, problem.ego);
  ctx.accel = accel_range(ctx.frame, params.a_max_mps2);
  ctx.speed.resize(static_cast<std::size_t>(params.horizon_steps) + 1);
  for (int k = 0; k <= params.horizon_steps; ++k)
    ctx.speed[static_cast<std::size_t>(k)] = speed_range(ctx.frame, k, params.v_cap_mps);
  ctx.jerk_norm = ctx.quanta.n_j * params.dj_mps3;
  ctx.accel_norm = ctx.quanta.n_g * ctx.quanta.qa_mps2;
  for (int ij = -ctx.quanta.n_j; ij <= ctx.quanta.n_j; ++ij)
    ctx.action_reward.push_back(action_reward(ij * params.dj_mps3, ctx.jerk_norm));
  ctx.exact = ctx.quanta.thinning == 1;
  ctx.stride = ctx.exact ? 6 : ctx.quanta.thinning;
  const std::int64_t ng = std::max<std::int64_t>(0, ctx.accel.hi - ctx.accel.lo + 1);
  for (std::int64_t g = ctx.accel.lo; g <= ctx.accel.hi; ++g)
    ctx.accel_factors.push_back(accel_factor(ctx.frame.accel(static_cast<int>(g)), ctx.accel_norm));
  if (ctx.exact) {
    for (int parity = 0; parity < 2; ++parity)
      for (std::int64_t g = ctx.accel.lo; g <= ctx.accel.hi; ++g)
        ctx.residue_table.push_back(ctx.residue_of(parity, static_cast<int>(g)));
  } else if (ng > 0) {
    // d = 3v + 3g + j over the speed indices of all layers, the allowed g and the jerks.
    std::int64_t v_lo = std::numeric_limits<std::int64_t>::max(), v_hi = std::numeric_limits<std::int64_t>::min();
    for (const IndexRange& r : ctx.speed) {
      if (r.empty()) continue;
      v_lo = std::min(v_lo, r.lo);
      v_hi = std::max(v_hi, r.hi);
    }
    if (v_lo <= v_hi && v_hi - v_lo < (std::int64_t{1} << 22)) {
      ctx.nearest_min = 3 * v_lo + 3 * ctx.accel.lo - ctx.quanta.n_j;
      const std::int64_t d_hi = 3 * v_hi + 3 * ctx.accel.hi + ctx.quanta.n_j;
      for (std::int64_t d = ctx.nearest_min; d <= d_hi; ++d)
        ctx.nearest_table.push_back(nearest_cell(d, ctx.stride));
    }
  }
  return ctx;
}

double PlanContext::accel_factor_of(int g) const {
  if (g >= accel.lo && g <= accel.hi) return accel_factors[static_cast<std::size_t>(g - accel.lo)];
  return accel_factor(frame.accel(g), accel_norm);
}

void SpeedFactorMemo::reset(std::int64_t v_lo, std::int64_t v_hi) {
  v_min = v_lo;
  const auto n = static_cast<std::size_t>(std::max<std::int64_t>(0, v_hi - v_lo + 1));
  vmax.assign(n, std::numeric_limits<double>::quiet_NaN());
  value.resize(n);
}

double SpeedFactorMemo::get(std::int64_t v, double speed_mps, double vmax_mps) {
  const auto i = static_cast<std::size_t>(v - v_min);
  if (!(vmax[i] == vmax_mps)) {
    vmax[i] = vmax_mps;
    value[i] = speed_factor(speed_mps, vmax_mps);
  }
  return value[i];
}

CellInfo cell_info(const PlanContext& ctx, int k, double l_m) {
  const Problem& p = *ctx.problem;
  CellInfo info{p.speed_limit.at(l_m), 1.0, false};
  if (l_m >= p.zones_from_m) {
    for (const Obstacle& o : p.obstacles) {
      const ZoneBounds& z = o.at_step[static_cast<std::size_t>(k)];
      if (in_prohibited_zone(z, l_m)) info.zone = true;
      info.att = std::min(info.att, attenuation(z, l_m));
    }
  }
  return info;
}

namespace {

// Upper bound of the (i_g, i_v) rows of layer k: every allowed i_g, and the allowed i_v within
// the spread that k steps can reach (|i_v' - i_v| <= 2|i_g| + n_j per step).
double rows_bound(const PlanContext& ctx, int k) {
  const double ng = static_cast<double>(ctx.accel.hi - ctx.accel.lo + 1);
  const double g_abs = std::max(std::abs(static_cast<double>(ctx.accel.lo)),
                                std::abs(static_cast<double>(ctx.accel.hi)));
  const IndexRange& s = ctx.speed[static_cast<std::size_t>(k)];
  const double speeds = static_cast<double>(s.hi - s.lo + 1);
  const double reach = 2.0 * k * (2.0 * g_abs + ctx.quanta.n_j) + 1.0;
  return std::max(1.0, ng) * std::max(1.0, std::min(speeds, reach));
}

}  // namespace

double grid_bytes_bound(const PlanContext& ctx) {
  double bytes = 0;
  for (int k = 0; k <= ctx.params.horizon_steps; ++k)
    bytes += rows_bound(ctx, k) * static_cast<double>(sizeof(RowSpan));
  return bytes;
}

double states_bound(const PlanContext& ctx) {
  // A row's positions lie within the spread of v*t over [0, v_cap], on cells of `stride` quanta.
  double states = 0;
  for (int k = 0; k <= ctx.params.horizon_steps; ++k) {
    const double cells = ctx.params.v_cap_mps * ctx.frame.time(k) /
                             (ctx.frame.ql_m * static_cast<double>(ctx.stride)) + 1.0;
    states += rows_bound(ctx, k) * cells;
  }
  return states;
}

namespace {

bool prohibited_cell(const WorkLayer& L, double speed_mps, std::int64_t entry) {
  const auto i = static_cast<std::size_t>(entry);
  return L.zone[i] != 0 || speed_mps > L.vmax_mps[i];
}

// No per-position tables (their capacity is kept for the next plan).
void clear_tables(WorkLayer& L) {
  L.tab_min = 0;
  L.vmax_mps.clear();
  L.att.clear();
  L.zone.clear();
  L.open.clear();
  L.run_end.clear();
  L.uniform_end.clear();
  L.att_padded.clear();
}

// Computes the per-cell tables, trims prohibited ends, lists non-empty rows and their offsets.
void finalize_layer(const PlanContext& ctx, WorkLayer& L) {
  resize_with_headroom(L.rows, L.grid.size());  // at most every entry is a row: pages touched once
  L.rows.clear();
  std::int64_t p_min = std::numeric_limits<std::int64_t>::max();
  std::int64_t p_max = std::numeric_limits<std::int64_t>::min();
  for (std::size_t gi = 0; gi < L.grid.size(); ++gi) {
    const RowSpan& r = L.grid[gi];
    if (r.empty()) continue;
    const int g = L.row_g(static_cast<std::int64_t>(gi));
    p_min = std::min(p_min, ctx.position_index(L.k, g, r.lo));
    p_max = std::max(p_max, ctx.position_index(L.k, g, r.hi));
  }
  L.states = 0;
  L.slots = 0;
  L.tab_step = ctx.exact ? 1 : ctx.stride;
  const std::int64_t blocks = L.speed_blocks();
  L.block_rows.assign(static_cast<std::size_t>(std::max(0, L.g_max - L.g_min + 1) * blocks) + 1, 0);
  if (p_min > p_max) {
    clear_tables(L);
    return;
  }
  L.tab_min = p_min;
  L.tab_min_cell = ctx.exact ? 0 : p_min / ctx.stride;  // thinned: p_min is a cell's index
  const auto entries = static_cast<std::size_t>((p_max - p_min) / L.tab_step + 1);
  resize_with_headroom(L.vmax_mps, entries);
  resize_with_headroom(L.att, entries);
  resize_with_headroom(L.zone, entries);
  resize_with_headroom(L.open, entries);
  resize_with_headroom(L.run_end, entries);
  resize_with_headroom(L.uniform_end, entries);
  for (std::size_t i = 0; i < entries; ++i) {
    const std::int64_t l = p_min + static_cast<std::int64_t>(i) * L.tab_step;
    const CellInfo info = cell_info(ctx, L.k, ctx.frame.position(L.k, l));
    L.vmax_mps[i] = info.vmax_mps;
    L.att[i] = info.att;
    L.zone[i] = info.zone ? 1 : 0;
    L.open[i] = info.zone ? 0.0 : 1.0;
  }
  if (!ctx.exact) {
    resize_with_headroom(L.att_padded, entries + 2 * static_cast<std::size_t>(kPad));
    std::fill(L.att_padded.begin(), L.att_padded.end(), 0.0);
    std::copy(L.att.begin(), L.att.end(), L.att_padded.begin() + kPad);
  }
  for (std::size_t i = entries; i-- > 0;) {
    const bool same = i + 1 < entries && L.vmax_mps[i + 1] == L.vmax_mps[i];
    L.run_end[i] = same ? L.run_end[i + 1] : static_cast<std::int64_t>(i);
    const bool alike = same && L.att[i + 1] == L.att[i] && L.zone[i + 1] == L.zone[i];
    L.uniform_end[i] = alike ? L.uniform_end[i + 1] : static_cast<std::int64_t>(i);
  }
  for (std::size_t gi = 0; gi < L.grid.size(); ++gi) {
    RowSpan& r = L.grid[gi];
    if (r.empty()) continue;
    const int g = L.row_g(static_cast<std::int64_t>(gi));
    const double speed = ctx.frame.speed(L.k, L.row_v(static_cast<std::int64_t>(gi)));
    while (r.lo <= r.hi && prohibited_cell(L, speed, entry_of(ctx, L, g, r.lo))) ++r.lo;
    while (r.lo <= r.hi && prohibited_cell(L, speed, entry_of(ctx, L, g, r.hi))) --r.hi;
    if (r.empty()) {
      r = RowSpan{};
      continue;
    }
    r.offset = L.slots + kPad;  // each row has its own padding before and after it
    r.index = static_cast<std::int64_t>(L.rows.size());
    L.states += r.size();
    L.slots += r.size() + 2 * kPad;
    L.rows.push_back(static_cast<std::int64_t>(gi));
    const std::int64_t v = L.row_v(static_cast<std::int64_t>(gi));
    ++L.block_rows[static_cast<std::size_t>((g - L.g_min) * blocks + (v - L.v_min) / kSpeedBlock) + 1];
  }
  for (std::size_t i = 1; i < L.block_rows.size(); ++i) L.block_rows[i] += L.block_rows[i - 1];
  resize_with_headroom(L.row_values, L.rows.size());  // (the sweep writes every entry)
}

void reset_layer(WorkLayer& L, int k) {
  L.k = k;
  L.g_min = 0;
  L.g_max = -1;
  L.v_min = 0;
  L.v_max = -1;
  L.grid.clear();
  L.rows.clear();
  L.states = 0;
  L.slots = 0;  // V and W point into the planner's arena, set after the forward pass
  clear_tables(L);  // a layer the forward pass does not reach has none
}

}  // namespace

std::int64_t reachable_set(const PlanContext& ctx, std::vector<WorkLayer>& layers) {
  const int n_t = ctx.params.horizon_steps;
  const int n_j = ctx.quanta.n_j;
  layers.resize(static_cast<std::size_t>(n_t) + 1);
  for (int k = 0; k <= n_t; ++k) reset_layer(layers[static_cast<std::size_t>(k)], k);

  WorkLayer& first = layers[0];
  const LatticeIndex& s0 = ctx.frame.initial;
  first.g_min = first.g_max = s0.g;
  first.v_min = first.v_max = s0.v;
  first.grid.assign(1, RowSpan{});
  first.grid[0].lo = first.grid[0].hi = ctx.cell_of(0, s0.g, s0.l);
  finalize_layer(ctx, first);
  std::int64_t total = first.states;

  for (int k = 0; k < n_t; ++k) {
    const WorkLayer& L = layers[static_cast<std::size_t>(k)];
    WorkLayer& N = layers[static_cast<std::size_t>(k) + 1];
    if (L.rows.empty()) break;
    const IndexRange& S = ctx.speed[static_cast<std::size_t>(k) + 1];
    // Bounding grid of the successor rows.
    int g_lo = std::numeric_limits<int>::max(), g_hi = std::numeric_limits<int>::min();
    std::int64_t v_lo = std::numeric_limits<std::int64_t>::max();
    std::int64_t v_hi = std::numeric_limits<std::int64_t>::min();
    for (std::int64_t gi : L.rows) {
      const int g = L.row_g(gi);
      const std::int64_t v = L.row_v(gi);
      g_lo = std::min(g_lo, g - n_j);
      g_hi = std::max(g_hi, g + n_j);
      v_lo = std::min(v_lo, v + 2 * std::int64_t{g} - n_j);
      v_hi = std::max(v_hi, v + 2 * std::int64_t{g} + n_j);
    }
    N.g_min = static_cast<int>(std::max<std::int64_t>(g_lo, ctx.accel.lo));
    N.g_max = static_cast<int>(std::min<std::int64_t>(g_hi, ctx.accel.hi));
    N.v_min = std::max(v_lo, S.lo);
    N.v_max = std::min(v_hi, S.hi);
    if (N.g_min > N.g_max || N.v_min > N.v_max) {
      N.g_min = 0, N.g_max = -1, N.v_min = 0, N.v_max = -1;
      break;
    }
    // (reset_layer emptied the grid: every entry is constructed empty here)
    resize_with_headroom(N.grid, static_cast<std::size_t>(N.g_max - N.g_min + 1) *
                                     static_cast<std::size_t>(N.v_max - N.v_min + 1));
    // Action ij of row (g, v) reaches (g + ij, v + 2g + ij): grid index base + ij * (nv + 1).
    const std::int64_t nv = N.v_max - N.v_min + 1;
    for (std::int64_t gi : L.rows) {
      const RowSpan& r = L.grid[static_cast<std::size_t>(gi)];
      const int g = L.row_g(gi);
      const std::int64_t v = L.row_v(gi);
      const std::int64_t v2 = v + 2 * std::int64_t{g};  // successor speed for ij = 0
      // the actions that stay in the grid (the others are not available: |a| > a_max, v < 0
      // or v > v_cap)
      const std::int64_t ij_lo = std::max<std::int64_t>({-n_j, N.g_min - g, N.v_min - v2});
      const std::int64_t ij_hi = std::min<std::int64_t>({n_j, N.g_max - g, N.v_max - v2});
      if (ij_lo > ij_hi) continue;
      std::int64_t ti = (g + ij_lo - N.g_min) * nv + (v2 + ij_lo - N.v_min);  // an index, not a
      for (std::int64_t ij = ij_lo; ij <= ij_hi; ++ij, ti += nv + 1) {         // pointer past the end
        RowSpan* t = &N.grid[static_cast<std::size_t>(ti)];
        const std::int64_t off = ctx.shift(k, g, v, static_cast<int>(ij));
        t->lo = std::min(t->lo, r.lo + off);
        t->hi = std::max(t->hi, r.hi + off);
      }
    }
    finalize_layer(ctx, N);
    total += N.states;
  }
  return total;
}

std::size_t plan_bytes(const std::vector<WorkLayer>& layers) {
  std::size_t bytes = 0;
  for (const WorkLayer& L : layers) {
    bytes += static_cast<std::size_t>(L.slots) * 2 * sizeof(double);
    bytes += L.grid.size() * sizeof(RowSpan) + L.rows.size() * sizeof(std::int64_t);
    bytes += L.vmax_mps.size() * (3 * sizeof(double) + 2 * sizeof(std::int64_t) + 1);
    bytes += L.att_padded.size() * sizeof(double);
  }
  return bytes;
}

}  // namespace merge::dmdp::detail
