#include "merge/dmdp/value_table.hpp"

#include <algorithm>
#include <limits>
#include "transition.hpp"

namespace merge::dmdp {

std::vector<ValueTable::Cell> ValueTable::best_over_time_position() const {
  std::vector<Cell> out;
  for (const ValueLayer& L : layers) {
    if (L.rows.empty()) continue;
    // Best value per position index; positions step by `step` quanta.
    const std::int64_t step = exact ? 1 : stride;
    std::int64_t lo = std::numeric_limits<std::int64_t>::max();
    std::int64_t hi = std::numeric_limits<std::int64_t>::min();
    for (const ValueRow& r : L.rows) {
      lo = std::min(lo, r.lo * stride + r.residue);
      hi = std::max(hi, r.hi * stride + r.residue);
    }
    std::vector<double> best(static_cast<std::size_t>((hi - lo) / step + 1), -1.0);
    for (const ValueRow& r : L.rows)
      for (std::int64_t c = r.lo; c <= r.hi; ++c) {
        double& b = best[static_cast<std::size_t>((c * stride + r.residue - lo) / step)];
        b = std::max(b, L.value[static_cast<std::size_t>(r.offset + (c - r.lo))]);
      }
    for (std::size_t i = 0; i < best.size(); ++i) {
      if (best[i] < 0) continue;  // no stored state at this position
      const std::int64_t l = lo + static_cast<std::int64_t>(i) * step;
      out.push_back({frame.time(L.k), frame.position(L.k, l), best[i]});
    }
  }
  return out;
}

double ValueTable::value_at(const LatticeIndex& s) const {
  if (s.k < 0 || s.k >= static_cast<int>(layers.size())) return 0.0;
  const ValueLayer& L = layers[static_cast<std::size_t>(s.k)];
  const auto it = std::lower_bound(L.rows.begin(), L.rows.end(), s, [](const ValueRow& r, const LatticeIndex& x) {
    return r.g < x.g || (r.g == x.g && r.v < x.v);
  });
  if (it == L.rows.end() || it->g != s.g || it->v != s.v) return 0.0;
  std::int64_t cell = 0;
  if (exact) {
    const std::int64_t d = s.l - it->residue;
    if (d % stride != 0) return 0.0;  // not a position of this row
    cell = d / stride;
  } else {
    cell = nearest_cell(s.l, stride);
  }
  if (cell < it->lo || cell > it->hi) return 0.0;
  return L.value[static_cast<std::size_t>(it->offset + (cell - it->lo))];
}

}  // namespace merge::dmdp
