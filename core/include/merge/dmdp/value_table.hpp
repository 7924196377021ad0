#pragma once
// The values computed by one plan, kept for visualisation (the "intermediate result", Fig. 9).
// Layer k holds rows (i_g, i_v); a row holds cells [lo, hi] of positions: cell c is the
// position index c*stride + residue. On the exact lattice stride is 6 (a row's reachable
// positions are one residue class modulo 6); with thinning it is the thinning factor and the
// residue is 0. Values of states outside the stored rows are 0.
#include <cstdint>
#include <vector>

#include "merge/dmdp/lattice.hpp"

namespace merge::dmdp {

struct ValueRow {
  int g = 0;                 // acceleration index
  std::int64_t v = 0;        // speed index
  std::int64_t lo = 0;       // first stored cell
  std::int64_t hi = -1;      // last stored cell (lo > hi: empty)
  std::int64_t offset = 0;   // index of cell lo in ValueLayer::value
  std::int64_t residue = 0;  // position index of cell c: c*stride + residue
};

struct ValueLayer {
  int k = 0;
  std::vector<ValueRow> rows;  // only non-empty rows
  std::vector<double> value;   // V(s) of every stored state, row after row
};

struct ValueTable {
  LatticeFrame frame;
  bool exact = true;        // thinning factor 1
  std::int64_t stride = 6;  // position quanta between the cells of a row
  std::vector<ValueLayer> layers;  // k = 0 .. n_t

  /// One point of the best value over (acceleration, speed) at a (time, position) cell.
  struct Cell {
    double t_s, l_m, value;
  };
  /// The best value over acceleration and speed of every stored (k, cell): the heat map of the
  /// value function over time and position.
  std::vector<Cell> best_over_time_position() const;
  /// V at exact indices (thinned: at the position's nearest cell), 0 if not stored.
  double value_at(const LatticeIndex& s) const;
};

}  // namespace merge::dmdp
