// The backward pass (docs/model.md §3 and §4): V at k = n_t is r_s/(1-gamma) (0 where
// prohibited); below, V(s) = max over available actions of r_a(j)*W(s') + gamma*V(s'), where
// W(s') = att(s')*r_s(s') if V(s') > 0, else 0 (so Q = 0 through a zero-value successor), and
// V = 0 on prohibited states and where no action is available. A layer depends only on the next
// one, so its rows are computed in parallel; each row is written by exactly one thread, with the
// same arithmetic whatever the thread count, so the results do not depend on it. The threads
// take blocks of speeds from the two ends of the layer (kSpeedBlock): a row's successors have
// nearly its speed, so a thread mostly reads values it wrote itself, from its own cache. On the
// 2-core machine measured, where a value written by the other core costs a transfer between
// cores, this made the 2-thread sweep 1.4 to 1.5 times faster than handing out rows in turn
// (docs/performance.md).
//
// A row (k, g, v) and action j lead to the row (k+1, g+j, v+2g+j) with every cell shifted by the
// same amount (PlanContext::shift), so a row's Q values for one action read one contiguous slice
// of the successor row: vectorised loops over blocks of cells (row_best).
//
// Uniform rows. V depends on the position only through the per-position tables (v_max, att,
// zones). A row whose cells all see the same table entries, and whose every action leads either
// nowhere (Q = 0 for every cell) or to a whole slice of a uniform successor row (the same Q for
// every cell), has the same V and W in every cell: they are computed once, with the same
// arithmetic as the per-cell path (so bit for bit equal to it), and kept in its RowValue; its
// cells are not written. A predecessor reads a uniform successor as a constant slice (the same
// Q on [c0, c1]). On an empty road with a flat limit every row is uniform; rows whose future
// meets vehicles or a varying limit are computed per cell.
//
// Zero cells. Where V(s') = 0, W(s') = 0 and Q = 0 through s', as through a successor that is not
// stored. Every row keeps the range [nz_lo, nz_hi] outside which its V is 0 (RowValue); a
// predecessor clips each action's slice to it and computes only the hull of its clipped slices,
// its other cells being 0. A row whose every action reaches zero cells only is a row of zeros:
// uniform, with V = 0, whatever its tables (near the vehicles, many states cannot avoid a
// prohibited one: on the paper's scenario 2 about two thirds of the states). The arithmetic of
// the cells that are computed does not change, so the values stay equal to the naive sweep's.
// GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 max intrinsic
// (_mm512_undefined_pd) when Eigen vectorises max(); it is not about our data.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>

#include "engine.hpp"
#include "rewards.hpp"

namespace merge::dmdp::detail {
namespace {

// One available action of a row: the cells [c0, c1] (relative to the row's first cell) whose
// successors are stored, and where they are: successor of cell c at W/V[base + c].
struct ActionSlice {
  std::int64_t c0, c1, base;
  double ra;          // r_a(j)
  const double* att;  // computed W (see "computed W"): att of the successor of cell c at att[c];
                      // nullptr: W is stored, at W[base + c]
  double rs;          // r_s of the successor row (computed W only)
};
// An action whose successors on [c0, c1] lie in a uniform row: the same Q for every cell.
struct ConstantSlice {
  std::int64_t c0, c1;
  double q;
};

// best[c] = max(best[c], q) on each constant slice.
void apply_constant_slices(const ConstantSlice* slices, int count, double* __restrict best) {
  for (int a = 0; a < count; ++a) {
    const ConstantSlice& s = slices[a];
    const double q = s.q;
    for (std::int64_t c = s.c0; c <= s.c1; ++c) best[c] = q > best[c] ? q : best[c];
  }
}

// best[c] = max(0, max over slices of ra*W[base+c] + gamma*V[base+c]) for c in [0, n), and
// garbage in best[n .. n + kBlock). Blocks of kBlock cells keep their running maximum in a
// register (an Eigen fixed-size array: one AVX-512 or two AVX2 registers) across all actions.
// With AVX-512 every slice is taken in every block, its loads masked to the block's cells in
// [c0, c1]: a masked-off lane reads nothing (it cannot fault, whatever its address) and gives
// Q = +0, which changes no maximum (Q >= 0), as a skipped slice does. A branch per block and
// slice instead, taken or not as the slices' ends fall in the row, cost more than the loads
// it saves. Otherwise a block that meets a slice is computed whole and the others are
// skipped: its reads reach at most kBlock - 1 cells past the successor row's ends, into the
// zero padding, where Q = 0 changes no maximum.
// The maximum of a set does not depend on the order it is taken in, so this equals the plain
// action-by-action loop bit for bit.
void row_best(const ActionSlice* slices, int count, const double* W, const double* V,
              double gamma, std::int64_t n, double* best) {
#if defined(__AVX512F__)
  // The same operations with AVX-512 intrinsics: Eigen 3.4's select() is not vectorised.
  static_assert(kBlock == 8, "one AVX-512 register per block");
  const __m512d g = _mm512_set1_pd(gamma);
  const __m512d zero = _mm512_setzero_pd();
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  for (std::int64_t b0 = 0; b0 < n; b0 += kBlock) {
    __m512d acc = zero;
    const __m512i cell = _mm512_add_epi64(_mm512_set1_epi64(b0), lane);
    for (int a = 0; a < count; ++a) {
      const ActionSlice& s = slices[a];
      // the block's cells in [c0, c1]; loads of the others are masked off (and cannot fault)
      const __mmask8 in = _mm512_cmp_epi64_mask(cell, _mm512_set1_epi64(s.c0), _MM_CMPINT_NLT) &
                          _mm512_cmp_epi64_mask(cell, _mm512_set1_epi64(s.c1), _MM_CMPINT_LE);
      const __m512d v = _mm512_maskz_loadu_pd(in, V + s.base + b0);
      __m512d w;
      if (s.att == nullptr) {
        w = _mm512_maskz_loadu_pd(in, W + s.base + b0);
      } else {  // W = V > 0 ? att * rs : 0, as finish_row would have stored it
        const __mmask8 positive = _mm512_cmp_pd_mask(v, zero, _CMP_GT_OQ);
        w = _mm512_maskz_mul_pd(positive, _mm512_maskz_loadu_pd(in, s.att + b0), _mm512_set1_pd(s.rs));
      }
      const __m512d q = _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(s.ra), w), _mm512_mul_pd(g, v));
      acc = _mm512_max_pd(q, acc);  // acc if equal: the same value either way
    }
    _mm512_storeu_pd(best + b0, acc);
  }
#else
  using Block = Eigen::Array<double, kBlock, 1>;
  using BlockMap = Eigen::Map<const Block, Eigen::Unaligned>;
  for (std::int64_t b0 = 0; b0 < n; b0 += kBlock) {
    Block acc = Block::Zero();
    for (int a = 0; a < count; ++a) {
      const ActionSlice& s = slices[a];
      if (b0 > s.c1 || b0 + kBlock - 1 < s.c0) continue;  // no successor stored: Q = 0
      const BlockMap v(V + s.base + b0);
      if (s.att == nullptr) {
        acc = acc.max(s.ra * BlockMap(W + s.base + b0) + gamma * v);
      } else {  // W = V > 0 ? att * rs : 0, as finish_row would have stored it
        const Block w = (v > 0.0).select(BlockMap(s.att + b0) * s.rs, Block::Zero());
        acc = acc.max(s.ra * w + gamma * v);
      }
    }
    Eigen::Map<Block, Eigen::Unaligned>(best + b0) = acc;
  }
#endif
}

// The cells [first, last] of a row where V > 0 (relative to its first cell), as finish_row
// found them while it wrote V; `known` false where it did not look (first_positive then).
struct PositiveCells {
  bool known = false;
  std::int64_t first = 0, last = -1;
};

// out[c] = b[c] * open[c] for c in [0, n) (b[c] = *b_all if b_all is set: a terminal row), and
// the cells where it is positive, counted from `base`. One pass: the row is not read back.
PositiveCells store_values(double* out, const double* b, const double* b_all, const double* open,
                           std::int64_t n, std::int64_t base) {
  PositiveCells p;
  p.known = true;
  p.first = base + n;
  p.last = base - 1;
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd();
  for (std::int64_t c = 0; c < n; c += kBlock) {
    const __mmask8 m = n - c >= kBlock ? __mmask8{0xFF} : static_cast<__mmask8>((1u << (n - c)) - 1);
    const __m512d bv = b_all != nullptr ? _mm512_set1_pd(*b_all) : _mm512_maskz_loadu_pd(m, b + c);
    const __m512d value = _mm512_mul_pd(bv, _mm512_maskz_loadu_pd(m, open + c));
    _mm512_mask_storeu_pd(out + c, m, value);
    const unsigned positive = _mm512_mask_cmp_pd_mask(m, value, zero, _CMP_GT_OQ);
    if (positive != 0) {
      if (p.first == base + n) p.first = base + c + __builtin_ctz(positive);
      p.last = base + c + (31 - __builtin_clz(positive));
    }
  }
#else
  for (std::int64_t c = 0; c < n; ++c) {
    const double value = (b_all != nullptr ? *b_all : b[c]) * open[c];
    out[c] = value;
    if (value > 0.0) {
      if (p.first == base + n) p.first = base + c;
      p.last = base + c;
    }
  }
#endif
  return p;
}

// V and W of one row from its best Q values. Prohibited cells get 0. The row is walked in runs
// of constant v_max(l) (precomputed per layer), so r_s costs one exp per run, not per state:
// on a flat speed limit one per row.
//
// Computed W. On a thinned lattice, a row whose cells all have the same v_max has one r_s, and
// W = V > 0 ? att * r_s : 0 with att from the layer's table (contiguous along the row): W is then
// not stored, the row keeps r_s (RowSpan::rs) and a predecessor computes W from V, the table and
// r_s with the same operations, so the values are the same bit for bit. This halves the memory
// written and read per state, which is what bounds the sweep (the value arrays of a plan, some
// 40 MB on R1, do not fit in the cache).
//
// Only the cells [h0, h1] of the row (relative to its first cell) are computed, from best[0 ..
// h1 - h0]: V = 0 on the others (zero cells). The kPad cells before h0 and after h1 are written
// with zeros, as the row's padding would be.
PositiveCells finish_row(const PlanContext& ctx, WorkLayer& L, const RowSpan& r, int g, std::int64_t v,
                         const double* best, bool terminal, std::int64_t h0, std::int64_t h1) {
  const double speed = ctx.frame.speed(L.k, v);
  const double fa = ctx.accel_factor_of(g);
  const double to_terminal = 1.0 / (1.0 - ctx.params.gamma);
  // Table entry of cell c: (c*stride + residue - tab_min) / tab_step, a fixed step per cell.
  const std::int64_t t_step = ctx.exact ? ctx.stride : 1;  // = stride / tab_step
  std::int64_t t = entry_of(ctx, L, g, r.lo + h0);
  double* V = L.V + r.offset + h0;
  double* W = L.W + r.offset + h0;
  const std::int64_t n = h1 - h0 + 1;
  RowValue& rv = L.row_values[static_cast<std::size_t>(r.index)];
  rv.uniform_v = -1.0;
  const bool one_vmax = (L.run_end[static_cast<std::size_t>(t)] - t) / t_step + 1 >= n;
  const bool store_w = ctx.exact || !one_vmax;
  for (std::int64_t p = 0; p < kPad; ++p) V[n + p] = V[-1 - p] = 0.0;  // padding after and before
  if (store_w)
    for (std::int64_t p = 0; p < kPad; ++p) W[n + p] = W[-1 - p] = 0.0;
  if (!store_w) {  // computed W: one run, V only
    const auto ti = static_cast<std::size_t>(t);
    const double vmax = L.vmax_mps[ti];
    if (speed > vmax) {
      for (std::int64_t c = 0; c < n; ++c) V[c] = 0.0;
      rv.rs = 0.0;
      return PositiveCells{true, h0 + n, h0 - 1};
    }
    const double rs = state_reward(fa, speed_factor(speed, vmax));
    const double end_value = rs * to_terminal;
    rv.rs = rs;
    return store_values(V, best, terminal ? &end_value : nullptr, L.open.data() + ti, n, h0);
  }
  rv.rs = -1.0;
  for (std::int64_t i = 0; i < n;) {
    const auto ti = static_cast<std::size_t>(t);
    const std::int64_t run = std::min(n - i, (L.run_end[ti] - t) / t_step + 1);
    const double vmax = L.vmax_mps[ti];
    if (speed > vmax) {  // above the speed limit: prohibited
      for (std::int64_t c = 0; c < run; ++c) V[i + c] = W[i + c] = 0.0;
    } else {
      const double rs = state_reward(fa, speed_factor(speed, vmax));
      const double end_value = rs * to_terminal;
      const double* open = L.open.data() + ti;
      const double* att = L.att.data() + ti;
      double* v_out = V + i;
      double* w_out = W + i;
      const double* b = best + i;
      if (t_step == 1) {  // thinned: the tables run along the row (vectorised loop)
        for (std::int64_t c = 0; c < run; ++c) {
          const double value = (terminal ? end_value : b[c]) * open[c];
          v_out[c] = value;
          w_out[c] = value > 0.0 ? att[c] * rs : 0.0;
        }
      } else {  // exact: every 6th table entry
        for (std::int64_t c = 0; c < run; ++c) {
          const double value = (terminal ? end_value : b[c]) * open[c * t_step];
          v_out[c] = value;
          w_out[c] = value > 0.0 ? att[c * t_step] * rs : 0.0;
        }
      }
    }
    i += run;
    t += run * t_step;
  }
  return {};
}

// The first cell c in [lo, hi] with V[c] > 0, or hi + 1. Reads up to kBlock - 1 cells past hi:
// the zeros finish_row writes after a row's computed cells. Near the vehicles most cells of a
// computed row can be zero, so the scan goes a vector at a time.
std::int64_t first_positive(const double* V, std::int64_t lo, std::int64_t hi) {
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd();
  for (; lo <= hi; lo += kBlock) {
    const __mmask8 positive = _mm512_cmp_pd_mask(_mm512_loadu_pd(V + lo), zero, _CMP_GT_OQ);
    if (positive != 0) return std::min(hi + 1, lo + __builtin_ctz(positive));
  }
  return hi + 1;
#else
  while (lo <= hi && !(V[lo] > 0.0)) ++lo;
  return lo;
#endif
}

// The last cell c in [lo, hi] with V[c] > 0, or lo - 1. Reads up to kBlock - 1 cells before lo:
// zeros (or cells before the first positive one, which first_positive found not positive).
std::int64_t last_positive(const double* V, std::int64_t lo, std::int64_t hi) {
#if defined(__AVX512F__)
  const __m512d zero = _mm512_setzero_pd();
  for (; hi >= lo; hi -= kBlock) {
    const __mmask8 positive = _mm512_cmp_pd_mask(_mm512_loadu_pd(V + hi - (kBlock - 1)), zero, _CMP_GT_OQ);
    if (positive != 0) return std::max(lo - 1, hi - (kBlock - 1) + (31 - __builtin_clz(positive)));
  }
  return lo - 1;
#else
  while (hi >= lo && !(V[hi] > 0.0)) --hi;
  return hi;
#endif
}

// The V and W of a uniform row (value `best` before the table factors, see finish_row), kept in
// its RowValue.
void finish_uniform_row(const PlanContext& ctx, WorkLayer& L, const RowSpan& r, int g, std::int64_t v,
                        double best, bool terminal, SpeedFactorMemo& sf) {
  const double speed = ctx.frame.speed(L.k, v);
  const std::int64_t t = entry_of(ctx, L, g, r.lo);
  const auto ti = static_cast<std::size_t>(t);
  const double vmax = L.vmax_mps[ti];
  double value = 0.0, w = 0.0;
  if (!(speed > vmax)) {
    const double rs = state_reward(ctx.accel_factor_of(g), sf.get(v, speed, vmax));
    const double to_terminal = 1.0 / (1.0 - ctx.params.gamma);
    value = (terminal ? rs * to_terminal : best) * L.open[ti];
    w = value > 0.0 ? L.att[ti] * rs : 0.0;
  }
  // Its cells and padding are not written: nothing reads them (WorkLayer::value_at).
  RowValue& rv = L.row_values[static_cast<std::size_t>(r.index)];
  rv.uniform_v = value;
  rv.uniform_w = w;
  rv.rs = -1.0;
  rv.nz_lo = 0;
  rv.nz_hi = value > 0.0 ? r.size() - 1 : -1;
}

// A row of zeros (V = W = 0 in every cell): uniform, nothing written.
void set_zero_row(WorkLayer& L, const RowSpan& r) {
  RowValue& rv = L.row_values[static_cast<std::size_t>(r.index)];
  rv.uniform_v = 0.0;
  rv.uniform_w = 0.0;
  rv.rs = -1.0;
  rv.nz_lo = 0;
  rv.nz_hi = -1;
}

// The cells of an end-of-horizon row (k = n_t) that Problem::terminal excludes: for each
// forbidden interval of the row's settled speed, the cells whose position lies in it, found by
// bisection (positions increase with the cell) with the same predicate as TerminalSet::excludes.
// Appends intervals [c0, c1] relative to r.lo; returns true if they cover the whole row.
bool excluded_cells(const PlanContext& ctx, const WorkLayer& L, int g, std::int64_t v,
                    const RowSpan& r, std::vector<std::pair<std::int64_t, std::int64_t>>& out) {
  out.clear();
  const double settled = settled_speed(ctx.frame.accel(g), ctx.frame.speed(L.k, v), ctx.params.j_max_mps3);
  auto position = [&](std::int64_t c) {
    return ctx.frame.position(L.k, ctx.position_index(L.k, g, c));
  };
  for (const PositionInterval& b : ctx.problem->terminal.row(settled)) {
    // first cell with position >= lo_m, last cell with position <= hi_m
    std::int64_t lo = r.lo, hi = r.hi + 1;
    while (lo < hi) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      if (position(mid) >= b.lo_m) hi = mid; else lo = mid + 1;
    }
    const std::int64_t first = lo;
    lo = r.lo - 1, hi = r.hi;
    while (lo < hi) {
      const std::int64_t mid = hi - (hi - lo) / 2;
      if (position(mid) <= b.hi_m) lo = mid; else hi = mid - 1;
    }
    const std::int64_t last = lo;
    if (first <= last) out.push_back({first - r.lo, last - r.lo});
  }
  std::sort(out.begin(), out.end());
  std::int64_t covered = 0;  // cells [0, covered) are excluded
  for (const auto& [c0, c1] : out) {
    if (c0 > covered) break;
    covered = std::max(covered, c1 + 1);
  }
  return covered >= r.size();
}

// True if the cells [lo, hi] of a row of (k, g) all see the same table entries.
bool uniform_tables(const PlanContext& ctx, const WorkLayer& L, int g, const RowSpan& r) {
  const std::int64_t t0 = entry_of(ctx, L, g, r.lo);
  const std::int64_t t1 = entry_of(ctx, L, g, r.hi);
  return L.uniform_end[static_cast<std::size_t>(t0)] >= t1;
}

// Calls fn(gi) for the rows of L with a speed index in [v_min + block*kSpeedBlock, v_min +
// (block+1)*kSpeedBlock), acceleration after acceleration.
template <class Fn>
void for_rows_in_block(const WorkLayer& L, std::size_t block, Fn&& fn) {
  const std::int64_t blocks = L.speed_blocks();
  for (int g = L.g_min; g <= L.g_max; ++g) {
    const auto j = static_cast<std::size_t>((g - L.g_min) * blocks + static_cast<std::int64_t>(block));
    for (std::int64_t i = L.block_rows[j]; i < L.block_rows[j + 1]; ++i) fn(L.rows[static_cast<std::size_t>(i)]);
  }
}

// One worker's scratch space, on cache lines of its own (its pair counter is written per row).
struct alignas(64) WorkerScratch {
  std::vector<double> best;      // best Q of a row's computed cells, and kBlock more (row_best)
  SpeedFactorMemo speed_factors;
  std::vector<std::pair<std::int64_t, std::int64_t>> excluded;  // excluded_cells of a row
  std::int64_t pairs = 0;        // state-action pairs of the rows this worker computed
};

// Scratch for each worker, `best` long enough for the longest row of every layer.
std::vector<WorkerScratch> make_scratch(const std::vector<WorkLayer>& layers, int workers) {
  std::size_t longest = 1;
  for (const WorkLayer& L : layers)
    for (std::int64_t gi : L.rows)
      longest = std::max(longest, static_cast<std::size_t>(L.grid[static_cast<std::size_t>(gi)].size()));
  std::vector<WorkerScratch> scratch(static_cast<std::size_t>(workers));
  for (WorkerScratch& w : scratch) w.best.assign(longest + kBlock, 0.0);
  return scratch;
}

// A row being computed and what is known of it so far.
struct RowInProgress {
  const RowSpan& r;
  int g;
  std::int64_t v;
  std::int64_t n;       // cells
  bool uniform;         // every cell has the same V and W (so far)
  double uniform_best;  // max(0, Q) over the actions, while the row is uniform
  std::int64_t h0, h1;  // the cells computed per cell, relative to the row's first
};

// The actions of a row that reach cells of nonzero value: slices of stored successor rows and
// constant slices of uniform ones.
struct RowActions {
  ActionSlice slices[2 * kMaxJerkLevels + 1];
  ConstantSlice constants[2 * kMaxJerkLevels + 1];
  int count_slices = 0, count_constants = 0;
};

// The sweep of layer L (time index k) from its successor layer N (nullptr when k = n_t).
struct LayerSweep {
  const PlanContext& ctx;
  WorkLayer& L;
  const WorkLayer* N;
  int k;
  bool terminal;          // k = n_t
  bool has_terminal_set;  // the problem has an end-of-horizon condition

  // V and W of row gi of L, and its RowValue, by the worker owning `w`.
  void compute_row(std::int64_t gi, WorkerScratch& w) const {
    const RowSpan& r = L.grid[static_cast<std::size_t>(gi)];
    const int g = L.row_g(gi);
    const std::int64_t n = r.size();
    // Uniform so far if the row's table entries agree. The cells computed one by one, [h0, h1]:
    // all of a terminal row; below n_t, the hull of the actions' slices (best_on_hull).
    RowInProgress row{r, g, L.row_v(gi), n, uniform_tables(ctx, L, g, r), 0.0,
                      terminal ? 0 : n, terminal ? n - 1 : -1};
    // End-of-horizon condition: a row it excludes whole is uniform with value 0 (terminal and
    // prohibited); one they exclude in part is computed per cell and then zeroed there.
    bool excluded_whole = false;
    w.excluded.clear();
    if (terminal && has_terminal_set) {
      excluded_whole = excluded_cells(ctx, L, g, row.v, r, w.excluded);
      if (!excluded_whole && !w.excluded.empty()) row.uniform = false;
    }
    if (!terminal) {
      RowActions actions;
      if (!gather_actions(row, actions, w.pairs)) {  // Q = 0 for every action and cell
        set_zero_row(L, r);
        return;
      }
      if (!row.uniform) best_on_hull(row, actions, w.best.data());
    }
    if (excluded_whole) set_zero_row(L, r);
    else if (row.uniform) finish_uniform_row(ctx, L, r, g, row.v, row.uniform_best, terminal, w.speed_factors);
    else store_computed_row(row, w.best.data(), w.excluded);
  }

  // The available actions of a row below n_t are those whose successor row lies in N's grid:
  // the forward pass bounded it by the allowed accelerations and speeds (reachable_set). Keeps
  // those that reach cells of nonzero value, adds the row's state-action pairs to `pairs`, and
  // marks the row not uniform unless each action gives one Q to all of its cells. Returns
  // false if it keeps none. The counts are kept in registers and tested there: tested from
  // RowActions, GCC read the two 4-byte counts with one 8-byte load, which cannot be forwarded
  // from the two stores and waits until they reach the cache.
  bool gather_actions(RowInProgress& row, RowActions& a, std::int64_t& pairs) const {
    const int n_j = ctx.quanta.n_j;
    const double gamma = ctx.params.gamma;
    const int g = row.g;
    const std::int64_t v = row.v, n = row.n;
    bool uniform = row.uniform;
    double uniform_best = row.uniform_best;
    int count_slices = 0, count_constants = 0;
    const std::int64_t v2_0 = v + 2 * std::int64_t{g};  // successor speed for ij = 0
    const int ij_lo = static_cast<int>(std::max<std::int64_t>({-n_j, N->g_min - g, N->v_min - v2_0}));
    const int ij_hi = static_cast<int>(std::min<std::int64_t>({n_j, N->g_max - g, N->v_max - v2_0}));
    if (ij_lo <= ij_hi) pairs += n * (ij_hi - ij_lo + 1);
    const std::int64_t nv2 = N->v_max - N->v_min + 1;
    // successor of action ij at grid index i2 (an index, not a pointer stepped past the end)
    std::int64_t i2 = ij_lo <= ij_hi ? N->grid_index(g + ij_lo, v2_0 + ij_lo) : 0;
    for (int ij = ij_lo; ij <= ij_hi; ++ij, i2 += nv2 + 1) {
      const RowSpan* r2 = &N->grid[static_cast<std::size_t>(i2)];
      if (r2->empty()) continue;  // every successor prohibited: Q = 0
      const RowValue& rv2 = N->row_values[static_cast<std::size_t>(r2->index)];
      if (rv2.nz_lo > rv2.nz_hi) continue;  // a row of zeros: Q = 0
      // Cell c of this row (relative) has its successor at cell c + d of r2 (relative).
      const std::int64_t d = row.r.lo + ctx.shift(k, g, v, ij) - r2->lo;
      const std::int64_t c0 = std::max<std::int64_t>(0, rv2.nz_lo - d);
      const std::int64_t c1 = std::min(n - 1, rv2.nz_hi - d);
      if (c0 > c1) continue;  // only zero cells reached: Q = 0
      const double ra = ctx.action_reward[static_cast<std::size_t>(ij + n_j)];
      if (rv2.uniform_v >= 0.0) {  // (> 0: a zero row was skipped above)
        const double q = ra * rv2.uniform_w + gamma * rv2.uniform_v;
        if (c0 == 0 && c1 == n - 1) uniform_best = uniform_best > q ? uniform_best : q;
        else uniform = false;
        a.constants[count_constants++] = {c0, c1, q};
      } else {
        uniform = false;
        // successor of cell c (relative) at r2->offset + c + d, its table entry (thinned)
        // at c + r.lo + off - tab_min_cell = c + d + r2->lo - tab_min_cell
        const double* att = rv2.rs >= 0.0
                                ? N->att_padded.data() + kPad + (d + r2->lo - N->tab_min_cell)
                                : nullptr;
        a.slices[count_slices++] = {c0, c1, r2->offset + d, ra, att, rv2.rs};
      }
    }
    row.uniform = uniform;
    row.uniform_best = uniform_best;
    a.count_slices = count_slices;
    a.count_constants = count_constants;
    return count_slices + count_constants > 0;
  }

  // Zero cells: best = 0 outside the hull [h0, h1] of the actions' slices, so V = 0 there. Sets
  // the row's [h0, h1], makes the slices relative to h0 and computes best[0 .. h1 - h0].
  void best_on_hull(RowInProgress& row, RowActions& a, double* best) const {
    std::int64_t h0 = row.h0, h1 = row.h1;
    for (int i = 0; i < a.count_slices; ++i) h0 = std::min(h0, a.slices[i].c0), h1 = std::max(h1, a.slices[i].c1);
    for (int i = 0; i < a.count_constants; ++i)
      h0 = std::min(h0, a.constants[i].c0), h1 = std::max(h1, a.constants[i].c1);
    for (int i = 0; i < a.count_slices; ++i) {
      ActionSlice& sl = a.slices[i];
      sl.c0 -= h0, sl.c1 -= h0, sl.base += h0;
      if (sl.att != nullptr) sl.att += h0;
    }
    for (int i = 0; i < a.count_constants; ++i) a.constants[i].c0 -= h0, a.constants[i].c1 -= h0;
    row_best(a.slices, a.count_slices, N->W, N->V, ctx.params.gamma, h1 - h0 + 1, best);
    apply_constant_slices(a.constants, a.count_constants, best);
    row.h0 = h0;
    row.h1 = h1;
  }

  // V and W of a row computed per cell, zeroed on its excluded cells, and the range of its
  // cells where V > 0 (W = 0 wherever V = 0).
  void store_computed_row(const RowInProgress& row, const double* best,
                          const std::vector<std::pair<std::int64_t, std::int64_t>>& excluded) const {
    const RowSpan& r = row.r;
    PositiveCells p = finish_row(ctx, L, r, row.g, row.v, best, terminal, row.h0, row.h1);
    double* V = L.V + r.offset;
    double* W = L.W + r.offset;
    for (const auto& [c0, c1] : excluded)
      for (std::int64_t c = c0; c <= c1; ++c) V[c] = W[c] = 0.0;  // (W unused if computed)
    if (!p.known || !excluded.empty()) {
      p.first = first_positive(V, row.h0, row.h1);
      p.last = last_positive(V, p.first, row.h1);
    }
    const std::int64_t lo = p.first, hi = p.last;
    if (lo > hi) {
      set_zero_row(L, r);
    } else {
      RowValue& rv = L.row_values[static_cast<std::size_t>(r.index)];
      rv.nz_lo = lo;
      rv.nz_hi = hi;
    }
  }
};

}  // namespace

std::int64_t value_sweep(const PlanContext& ctx, std::vector<WorkLayer>& layers, ThreadPool& pool) {
  const int n_t = ctx.params.horizon_steps;
  const bool has_terminal_set = !ctx.problem->terminal.empty();
  std::vector<WorkerScratch> scratch = make_scratch(layers, pool.size());
  for (int k = n_t; k >= 0; --k) {
    WorkLayer& L = layers[static_cast<std::size_t>(k)];
    if (L.rows.empty()) continue;
    const bool terminal = k == n_t;
    const WorkLayer* N = terminal ? nullptr : &layers[static_cast<std::size_t>(k) + 1];
    const LayerSweep sweep{ctx, L, N, k, terminal, has_terminal_set};
    for (WorkerScratch& w : scratch) w.speed_factors.reset(L.v_min, L.v_max);
    auto job = [&](std::size_t begin, std::size_t end, int worker) {
      WorkerScratch& w = scratch[static_cast<std::size_t>(worker)];
      for (std::size_t block = begin; block < end; ++block)
        for_rows_in_block(L, block, [&](std::int64_t gi) { sweep.compute_row(gi, w); });
    };
    pool.parallel_for(static_cast<std::size_t>(L.speed_blocks()), 1, job, /*two_ended=*/true);
  }
  std::int64_t total = 0;
  for (const WorkerScratch& w : scratch) total += w.pairs;
  return total;
}

}  // namespace merge::dmdp::detail
