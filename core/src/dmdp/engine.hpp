#pragma once
// Internal data of one plan: the reachable rows of every time layer, their per-cell tables and
// values. Shared by reachable_set.cpp (forward pass), value_sweep.cpp (backward pass) and
// plan_extraction.cpp.
#include <cstdint>
#include <limits>
#include <vector>

#include "merge/dmdp/lattice.hpp"
#include "merge/dmdp/lattice_params.hpp"
#include "merge/dmdp/problem.hpp"
#include "merge/dmdp/result.hpp"
#include "thread_pool.hpp"
#include "quanta.hpp"
#include "transition.hpp"

namespace merge::dmdp::detail {

/// v.resize(n), growing the storage by half as much again when it must grow, and touching it
/// all then: the next plans of a closed loop, whose layers change size a little, then reuse
/// memory whose pages are mapped, instead of paying page faults (some 20 us each on the machine
/// measured, docs/performance.md; a plan once spent 15 ms in them) in the middle of a control
/// period.
template <class T>
void resize_with_headroom(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) v.resize(n + n / 2);
  v.resize(n);
}

/// Speeds per block of a layer's rows (WorkLayer::block_rows): the sweep's threads take blocks.
inline constexpr std::int64_t kSpeedBlock = 16;

/// The sweep keeps one row's actions on the stack: n_j may not exceed this.
inline constexpr int kMaxJerkLevels = 64;
/// Cells per vector block of the sweep, and the zeros stored before and after every row so that
/// a block may read up to kBlock - 1 cells past a row's ends (V = W = 0 there: Q = 0).
inline constexpr std::int64_t kBlock = 8;
inline constexpr std::int64_t kPad = kBlock;

/// One (k, i_g, i_v) row: the cells [lo, hi] of its positions. Cell c is the position index
/// c*stride + residue(k, i_g) (see PlanContext).
struct RowSpan {
  std::int64_t lo = std::numeric_limits<std::int64_t>::max();
  std::int64_t hi = std::numeric_limits<std::int64_t>::min();
  std::int64_t offset = 0;  // index of cell lo in the layer's value arrays
  std::int64_t index = -1;  // position in WorkLayer::rows and WorkLayer::row_values
  bool empty() const { return lo > hi; }
  std::int64_t size() const { return empty() ? 0 : hi - lo + 1; }
};

/// What the sweep learns about a row, kept apart from RowSpan so that the forward pass of the
/// next plan, which rewrites the RowSpans, does not have to take back cache lines the other
/// threads wrote.
struct RowValue {
  // A uniform row: every cell has the same V and W, kept here only: its cells in the value
  // arrays are not written (value_sweep.cpp, "uniform rows"). Read values through value_at.
  double uniform_v = -1.0;  // V of every cell, or -1 if the row is not uniform
  double uniform_w = 0.0;   // W of every cell of a uniform row
  // W of a thinned row with one v_max over its cells is not stored: W = V > 0 ? att * rs : 0,
  // from the layer's att table and this r_s (value_sweep.cpp, "computed W"). -1: W is stored.
  double rs = -1.0;
  // The cells, relative to the row's first cell, outside which V = 0 (and so W = 0): a stored
  // row's cells are written on [nz_lo - kPad, nz_hi + kPad] only (the rest is not read), a
  // predecessor clips its slices to this range (value_sweep.cpp, "zero cells"). Empty
  // (nz_lo > nz_hi) for a row of zeros, which is then also uniform with V = 0.
  std::int64_t nz_lo = 0, nz_hi = -1;
};

struct WorkLayer {
  int k = 0;
  // The dense grid of rows: g in [g_min, g_max], v in [v_min, v_max].
  int g_min = 0, g_max = -1;
  std::int64_t v_min = 0, v_max = -1;
  std::vector<RowSpan> grid;
  std::vector<std::int64_t> rows;  // grid indices of the non-empty rows, in grid order
  std::vector<RowValue> row_values;  // per row of `rows`: written by the sweep for every row
  // The rows by blocks of kSpeedBlock speeds from v_min, for the sweep's threads: the rows of
  // acceleration index g with a speed in block b are rows[i] for i in [block_rows[j],
  // block_rows[j + 1]), j = (g - g_min) * speed_blocks() + b (`rows` is in grid order).
  std::vector<std::int64_t> block_rows;
  std::int64_t speed_blocks() const { return (v_max - v_min + kSpeedBlock) / kSpeedBlock; }
  // Per-position tables of the layer: entry t is position index tab_min + t*tab_step
  // (tab_step = 1 on the exact lattice, the thinning factor otherwise).
  std::int64_t tab_min = 0;
  std::int64_t tab_step = 1;
  std::int64_t tab_min_cell = 0;  // thinned: tab_min / stride (entry of cell c: c - tab_min_cell)
  std::vector<double> vmax_mps;    // v_max(l) there
  std::vector<double> att;         // min_i att(s, i) there (1 with no vehicles)
  std::vector<double> att_padded;  // thinned only: att with kPad zeros before and after
  std::vector<std::uint8_t> zone;  // 1 if inside some prohibited zone
  std::vector<double> open;        // 0 inside a prohibited zone, else 1 (a multiplier)
  std::vector<std::int64_t> run_end;  // last entry of the run of equal v_max containing entry t
  std::vector<std::int64_t> uniform_end;  // last entry of the run of equal v_max, att and zone
  // Values of the stored states, row after row, each row between its own kPad slots before and
  // after it. The sweep writes a row's computed cells [h0, h1] and kPad zeros on either side of
  // them (value_sweep.cpp, finish_row); the rest of the row, outside [nz_lo, nz_hi], is never
  // read (value_at returns 0 there), and a uniform row writes nothing.
  // In the plan's arena (Planner: one buffer for all layers, so that a closed loop whose layers
  // change size does not reallocate): `slots` entries each.
  double* V = nullptr;  // V(s)
  double* W = nullptr;  // V(s) > 0 ? att * r_s(s) : 0, the reward factor of entering s
  std::int64_t states = 0;   // stored states
  std::int64_t slots = 0;    // array entries: states plus padding

  /// V of cell `cell` of a stored row (uniform or not).
  double value_at(const RowSpan& r, std::int64_t cell) const {
    const RowValue& rv = row_values[static_cast<std::size_t>(r.index)];
    if (rv.uniform_v >= 0.0) return rv.uniform_v;
    const std::int64_t c = cell - r.lo;
    return c < rv.nz_lo || c > rv.nz_hi ? 0.0 : V[r.offset + c];
  }
  std::int64_t grid_index(int g, std::int64_t v) const {
    if (g < g_min || g > g_max || v < v_min || v > v_max) return -1;
    return static_cast<std::int64_t>(g - g_min) * (v_max - v_min + 1) + (v - v_min);
  }
  const RowSpan* row(int g, std::int64_t v) const {
    const std::int64_t i = grid_index(g, v);
    return i < 0 ? nullptr : &grid[static_cast<std::size_t>(i)];
  }
  int row_g(std::int64_t grid_i) const {
    return g_min + static_cast<int>(grid_i / (v_max - v_min + 1));
  }
  std::int64_t row_v(std::int64_t grid_i) const { return v_min + grid_i % (v_max - v_min + 1); }
};

/// Everything one plan needs, prepared once.
struct PlanContext {
  const Problem* problem = nullptr;
  LatticeParams params;
  Quanta quanta;
  LatticeFrame frame;
  IndexRange accel;               // allowed i_g
  std::vector<IndexRange> speed;  // allowed i_v per layer
  std::vector<double> action_reward;  // r_a(i_j*dj) for i_j = -n_j..n_j
  double accel_norm = 0;          // n_g*qa
  double jerk_norm = 0;           // n_j*dj
  // Cell layout. On the exact lattice (thinning 1) the positions reachable in a row (k, g, v)
  // are one residue class modulo 6: l - l0 = g - g0 (mod 3), and
  // l - l0 = k*(v0 + g0) + g - g0 (mod 2) (from l' - l = 3v + 3g + j and v - v0 = g - g0 mod 2).
  // So rows store every 6th position (stride 6, residue(k, g)): the exact lattice, 6 times
  // smaller. With thinning m > 1, cells are m quanta wide, residue 0, successors rounded.
  bool exact = true;
  std::int64_t stride = 6;

  static std::int64_t mod(std::int64_t a, std::int64_t b) {
    const std::int64_t r = a % b;
    return r < 0 ? r + b : r;
  }
  std::int64_t residue_of(int k, int g) const {
    if (!exact) return 0;
    const LatticeIndex& s0 = frame.initial;
    const std::int64_t r3 = mod(s0.l + (g - s0.g), 3);
    const std::int64_t r2 = mod(s0.l + mod(k, 2) * mod(s0.v + s0.g, 2) + (g - s0.g), 2);
    return (r3 % 2 == r2) ? r3 : r3 + 3;
  }
  // Tables of the two functions below (make_context): residue_of per (k mod 2, g), and
  // nearest_cell(d, stride) per d; the functions compute what the tables do not hold.
  std::vector<std::int64_t> residue_table;  // [(k & 1) * (accel.hi - accel.lo + 1) + g - accel.lo]
  std::vector<std::int64_t> nearest_table;  // [d - nearest_min]
  std::int64_t nearest_min = 0;
  std::int64_t residue(int k, int g) const {
    if (!exact) return 0;
    if (g >= accel.lo && g <= accel.hi)
      return residue_table[static_cast<std::size_t>((k & 1) * (accel.hi - accel.lo + 1) + (g - accel.lo))];
    return residue_of(k, g);
  }
  /// The cell shift of action ij from row (k, g, v): successor cell = cell + shift.
  std::int64_t shift(int k, int g, std::int64_t v, int ij) const {
    const std::int64_t d = 3 * v + 3 * std::int64_t{g} + ij;
    if (!exact) {
      const std::int64_t i = d - nearest_min;
      if (i >= 0 && i < static_cast<std::int64_t>(nearest_table.size()))
        return nearest_table[static_cast<std::size_t>(i)];
      return nearest_cell(d, stride);
    }
    // residue(k, g) + d - residue(k+1, g+ij) is a multiple of 6 (see above).
    return (residue(k, g) + d - residue(k + 1, g + ij)) / 6;
  }
  std::vector<double> accel_factors;  // accel_factor of every allowed g: [g - accel.lo]
  double accel_factor_of(int g) const;
  /// The cell holding position index l in a row of (k, g) (nearest cell when thinned).
  std::int64_t cell_of(int k, int g, std::int64_t l) const {
    if (!exact) return nearest_cell(l, stride);
    const std::int64_t d = l - residue(k, g);
    return d >= 0 ? d / 6 : -((-d + 5) / 6);  // floor; exact for reachable positions
  }
  std::int64_t position_index(int k, int g, std::int64_t cell) const {
    return cell * stride + residue(k, g);
  }
};

PlanContext make_context(const Problem& problem, const LatticeParams& params);

/// The table entry of cell `cell` of a row of (L.k, g): (position index - tab_min) / tab_step,
/// without a division.
inline std::int64_t entry_of(const PlanContext& ctx, const WorkLayer& L, int g, std::int64_t cell) {
  if (ctx.exact) return cell * 6 + ctx.residue(L.k, g) - L.tab_min;
  return cell - L.tab_min_cell;
}

/// r_s's speed factor of one worker's rows in one layer, computed once per (speed index, v_max):
/// rows of the same speed and different accelerations share it.
struct SpeedFactorMemo {
  std::int64_t v_min = 0;
  std::vector<double> vmax, value;  // per speed index; vmax NaN: not computed
  void reset(std::int64_t v_lo, std::int64_t v_hi);
  double get(std::int64_t v, double speed_mps, double vmax_mps);
};

/// Prohibited-zone and attenuation data of one position at layer k.
struct CellInfo {
  double vmax_mps;
  double att;
  bool zone;
};
CellInfo cell_info(const PlanContext& ctx, int k, double l_m);

/// Upper bound of the bytes of the row grids, computed without allocating anything.
double grid_bytes_bound(const PlanContext& ctx);
/// Upper bound of the reachable states, computed without allocating anything.
double states_bound(const PlanContext& ctx);

/// Forward pass: the rows reachable from the initial state (hulls of positions per row), with
/// prohibited cells trimmed at both ends of a row and fully prohibited rows dropped. Fills
/// layers[0..n_t] without allocating V/W. Returns the total states.
std::int64_t reachable_set(const PlanContext& ctx, std::vector<WorkLayer>& layers);

/// [bytes] memory of the value arrays and tables for the layers of reachable_set.
std::size_t plan_bytes(const std::vector<WorkLayer>& layers);

/// Backward pass: V and W of every layer from k = n_t down to 0. Returns state-action pairs.
std::int64_t value_sweep(const PlanContext& ctx, std::vector<WorkLayer>& layers, ThreadPool& pool);

/// The greedy plan from the initial state (tie rule: docs/model.md §3.4).
void extract_plan(const PlanContext& ctx, const std::vector<WorkLayer>& layers, PlanResult& out);

}  // namespace merge::dmdp::detail
