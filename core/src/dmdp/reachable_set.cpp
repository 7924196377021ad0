// The forward pass (model page, section 3: "only states reachable from the initial state need
// values"): for every time layer, the (i_g, i_v) rows reachable from the initial state and, per
// row, the hull [lo, hi] of reachable position cells. Prohibited cells at the two ends of a row
// are trimmed (they are terminal, value 0, and have no successors); a fully prohibited row is
// dropped. Prohibited cells inside a row stay (value 0).
#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "merge/dmdp/rewards.hpp"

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
  ctx.inverse_2stride = 1.0 / (2.0 * static_cast<double>(ctx.stride));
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

// The per-position tables of layer L for the position indices [p_min, p_max] (a superset of the
// positions of its rows; thinned: multiples of the stride).
void compute_tables(const PlanContext& ctx, WorkLayer& L, std::int64_t p_min, std::int64_t p_max) {
  L.tab_step = ctx.exact ? 1 : ctx.stride;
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
}

// Trims the prohibited cells at both ends of row (g, speed) (the tables must cover it). Returns
// false if none is left.
bool trim_row(const PlanContext& ctx, const WorkLayer& L, RowSpan& r, int g, double speed_mps) {
  while (r.lo <= r.hi && prohibited_cell(L, speed_mps, entry_of(ctx, L, g, r.lo))) ++r.lo;
  while (r.lo <= r.hi && prohibited_cell(L, speed_mps, entry_of(ctx, L, g, r.hi))) --r.hi;
  return !r.empty();
}

// Sets grid entry gi of L to row r of (g, v) (trimmed; empty or not), with its next_lo/next_hi;
// a non-empty row is added to `reach`.
void set_row(const PlanContext& ctx, WorkLayer& L, std::int64_t gi, int g, std::int64_t v,
             const RowSpan& r, LayerReach& reach) {
  const auto i = static_cast<std::size_t>(gi);
  if (r.empty()) {
    L.grid[i] = RowSpan{};
    L.next_lo[i] = kNoNextLo;
    L.next_hi[i] = kNoNextHi;
    return;
  }
  L.grid[i] = RowSpan{r.lo, r.hi, 0, -1};
  // the position moves by 3v + 3g + ij quanta in a step (engine.hpp, PlanContext)
  const std::int64_t step = 3 * v + 3 * std::int64_t{g};
  L.next_lo[i] = ctx.position_index(L.k, g, r.lo) + step;
  L.next_hi[i] = ctx.position_index(L.k, g, r.hi) + step;
  reach.add(g, v, L.next_lo[i], L.next_hi[i]);
}

// Appends the non-empty row at grid index gi to L.rows, with its offset in the value arrays.
void append_row(WorkLayer& L, std::int64_t gi) {
  RowSpan& r = L.grid[static_cast<std::size_t>(gi)];
  r.offset = L.slots + kPad;  // each row has its own padding before and after it
  r.index = static_cast<std::int64_t>(L.rows.size());
  L.states += r.size();
  L.slots += r.size() + 2 * kPad;
  L.rows.push_back(gi);
}

void clear_layer(WorkLayer& L, int k) {
  L.k = k;
  L.g_min = 0;
  L.g_max = -1;
  L.v_min = 0;
  L.v_max = -1;
  L.rows.clear();  // (the grid keeps its memory: the forward pass overwrites what it uses)
  L.row_values.clear();
  L.g_rows.assign(1, 0);
  L.reach = LayerReach{};
  L.tab_min = 0;  // the tables (capacity kept): a layer the forward pass does not reach has none
  L.vmax_mps.clear();
  L.att.clear();
  L.zone.clear();
  L.open.clear();
  L.run_end.clear();
  L.uniform_end.clear();
  L.att_padded.clear();
  L.states = 0;
  L.slots = 0;  // V and W point into the planner's arena, set after the forward pass
}

// Successor speeds gathered at once (a vector register's worth of loop iterations, on the stack).
constexpr std::int64_t kSpeedBlock = 32;

// One step k -> k+1 of the forward pass. The row (k+1, g2, v2) is reached from the rows
// (k, g2 - ij, v2 - 2(g2 - ij) - ij) by jerk ij: its positions are the hull over them of
// [next_lo + ij, next_hi + ij] (the nearest cells when thinned: rounding is monotone, so the
// hull of the rounded positions is the rounding of the hull). So every successor entry is a
// minimum and a maximum over at most 2 n_j + 1 source entries, and for a fixed ij the sources
// of consecutive speeds v2 are consecutive entries of one source row of the grid: a vectorised
// gather, block of speeds by block, instead of a scatter from every source row. The tables of
// layer k+1 are computed first, on a superset of its positions, so that a row can be trimmed as
// soon as it is gathered.
//
// It runs on the calling thread. Run on both cores of this VM, by blocks of speeds (and then
// listed in grid order), it was slower in the closed loop (1.8-1.9 against 1.5-1.7 ms per plan
// on the paper's scenarios, 8 runs each): a line written by one core and read by the other costs
// a transfer between them, and the rows written here are read by both threads of the sweep.
void forward_step(const PlanContext& ctx, const WorkLayer& L, WorkLayer& N) {
  const int k = L.k;
  const int n_j = ctx.quanta.n_j;
  const IndexRange& S = ctx.speed[static_cast<std::size_t>(k) + 1];
  const LayerReach& from = L.reach;
  N.g_min = static_cast<int>(std::max<std::int64_t>(std::int64_t{from.g_first} - n_j, ctx.accel.lo));
  N.g_max = static_cast<int>(std::min<std::int64_t>(std::int64_t{from.g_last} + n_j, ctx.accel.hi));
  N.v_min = std::max(from.key_min - n_j, S.lo);
  N.v_max = std::min(from.key_max + n_j, S.hi);
  if (N.g_min > N.g_max || N.v_min > N.v_max) {
    clear_layer(N, N.k);
    return;
  }
  const int ng = N.g_max - N.g_min + 1;
  const std::int64_t nv = N.v_max - N.v_min + 1, nv_l = L.v_max - L.v_min + 1;
  const auto entries = static_cast<std::size_t>(ng) * static_cast<std::size_t>(nv);
  resize_with_headroom(N.grid, entries);
  resize_with_headroom(N.next_lo, entries);
  resize_with_headroom(N.next_hi, entries);
  if (ctx.exact) {
    compute_tables(ctx, N, from.next_min - n_j, from.next_max + n_j);
  } else {
    compute_tables(ctx, N, nearest_cell(from.next_min - n_j, ctx.stride) * ctx.stride,
                   nearest_cell(from.next_max + n_j, ctx.stride) * ctx.stride);
  }
  // At most every entry is a row: its pages touched once (resize_with_headroom), then reused.
  resize_with_headroom(N.rows, entries);
  N.rows.clear();
  N.states = 0;
  N.slots = 0;
  LayerReach reach;  // (a local: the stores into the grid may not alias it)
  N.g_rows.assign(static_cast<std::size_t>(ng) + 1, 0);
  for (int g2i = 0; g2i < ng; ++g2i) {
    const int g2 = N.g_min + g2i;
    const std::int64_t base = static_cast<std::int64_t>(g2i) * nv - N.v_min;  // grid index of v2 = 0
    for (std::int64_t t0 = N.v_min; t0 <= N.v_max; t0 += kSpeedBlock) {
      const std::int64_t width = std::min(kSpeedBlock, N.v_max + 1 - t0);
      std::int64_t lo[kSpeedBlock], hi[kSpeedBlock];  // positions of the speeds t0 + i
      for (std::int64_t i = 0; i < width; ++i) lo[i] = kNoNextLo, hi[i] = kNoNextHi;
      for (int ij = -n_j; ij <= n_j; ++ij) {
        const int g = g2 - ij;
        if (g < L.g_min || g > L.g_max) continue;
        const std::int64_t dv = 2 * std::int64_t{g} + ij;  // v2 = v + dv
        const std::int64_t a = std::max(t0, L.v_min + dv), b = std::min(t0 + width - 1, L.v_max + dv);
        if (a > b) continue;
        const auto src = static_cast<std::size_t>(static_cast<std::int64_t>(g - L.g_min) * nv_l + (a - dv - L.v_min));
        const std::int64_t* __restrict s_lo = L.next_lo.data() + src;
        const std::int64_t* __restrict s_hi = L.next_hi.data() + src;
        std::int64_t* __restrict d_lo = lo + (a - t0);
        std::int64_t* __restrict d_hi = hi + (a - t0);
        for (std::int64_t i = 0; i <= b - a; ++i) {
          d_lo[i] = std::min(d_lo[i], s_lo[i] + ij);
          d_hi[i] = std::max(d_hi[i], s_hi[i] + ij);
        }
      }
      for (std::int64_t i = 0; i < width; ++i) {
        const std::int64_t v2 = t0 + i;
        RowSpan r;
        if (lo[i] <= hi[i]) {
          r.lo = ctx.cell_of(N.k, g2, lo[i]);
          r.hi = ctx.cell_of(N.k, g2, hi[i]);
          if (!trim_row(ctx, N, r, g2, ctx.frame.speed(N.k, v2))) r = RowSpan{};
        }
        set_row(ctx, N, base + v2, g2, v2, r, reach);
        if (!r.empty()) append_row(N, base + v2);  // in grid order
      }
    }
    N.g_rows[static_cast<std::size_t>(g2i) + 1] = static_cast<std::int64_t>(N.rows.size());
  }
  N.reach = reach;
  resize_with_headroom(N.row_values, N.rows.size());  // (the sweep writes every entry)
}

}  // namespace

std::int64_t reachable_set(const PlanContext& ctx, std::vector<WorkLayer>& layers) {
  const int n_t = ctx.params.horizon_steps;
  layers.resize(static_cast<std::size_t>(n_t) + 1);
  for (int k = 0; k <= n_t; ++k) clear_layer(layers[static_cast<std::size_t>(k)], k);

  // Layer 0: the initial state's row, with tables on its one cell.
  WorkLayer& first = layers[0];
  const LatticeIndex& s0 = ctx.frame.initial;
  first.g_min = first.g_max = s0.g;
  first.v_min = first.v_max = s0.v;
  first.grid.resize(1);
  first.next_lo.resize(1);
  first.next_hi.resize(1);
  RowSpan r0;
  r0.lo = r0.hi = ctx.cell_of(0, s0.g, s0.l);
  const std::int64_t p0 = ctx.position_index(0, s0.g, r0.lo);
  compute_tables(ctx, first, p0, p0);
  if (!trim_row(ctx, first, r0, s0.g, ctx.frame.speed(0, s0.v))) r0 = RowSpan{};
  set_row(ctx, first, 0, s0.g, s0.v, r0, first.reach);
  if (!r0.empty()) append_row(first, 0);
  first.g_rows = {0, static_cast<std::int64_t>(first.rows.size())};
  first.row_values.resize(first.rows.size());
  std::int64_t total = first.states;

  for (int k = 0; k < n_t; ++k) {
    const WorkLayer& L = layers[static_cast<std::size_t>(k)];
    WorkLayer& N = layers[static_cast<std::size_t>(k) + 1];
    if (L.rows.empty()) break;
    forward_step(ctx, L, N);
    total += N.states;
  }
  return total;
}

std::size_t plan_bytes(const std::vector<WorkLayer>& layers) {
  std::size_t bytes = 0;
  for (const WorkLayer& L : layers) {
    bytes += static_cast<std::size_t>(L.slots) * 2 * sizeof(double);
    // (a layer's grid may hold more entries than its bounds use, from earlier plans)
    const std::size_t grid_entries = L.g_min > L.g_max || L.v_min > L.v_max
        ? 0 : static_cast<std::size_t>(L.g_max - L.g_min + 1) * static_cast<std::size_t>(L.v_max - L.v_min + 1);
    bytes += grid_entries * (sizeof(RowSpan) + 2 * sizeof(std::int64_t)) + L.rows.size() * sizeof(std::int64_t);
    bytes += L.vmax_mps.size() * (3 * sizeof(double) + 2 * sizeof(std::int64_t) + 1);
    bytes += L.att_padded.size() * sizeof(double);
  }
  return bytes;
}

}  // namespace merge::dmdp::detail
