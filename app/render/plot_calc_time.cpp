// Figure 6: calculation time per re-plan over the run, with min / mean / max (paper Table 1).
#include <algorithm>
#include <numeric>

#include "render/figure_common.hpp"

namespace merge::render {

using detail::ego_style;

namespace {

// How the run's plans were computed, for its statistics line.
std::string threads_note(const EgoTrack& e) {
  if (e.plan_threads <= 0) return "";
  if (e.planned_ahead) return " (1 thread a plan, two at a time)";
  return " (" + std::to_string(e.plan_threads) + (e.plan_threads == 1 ? " thread)" : " threads)");
}

}  // namespace

FigureLayout plot_calc_time(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                            const PlotStyle& st, const FigureView& view) {
  PlotCanvas c(dl, min, max, st);
  detail::set_title_and_labels(c, FigureKind::kCalcTime, d, "time t [s]", "calculation time [ms]");
  std::vector<std::string> stats;
  DataBounds b;
  std::size_t first = d.egos.size();
  for (std::size_t i = 0; i < d.egos.size(); ++i) {
    const EgoTrack& e = d.egos[i];
    if (e.plan_ms.empty()) continue;
    if (first == d.egos.size()) first = i;
    c.add_legend_line(e.planner + " re-plans", ego_style(st, d, i));
    const auto [lo, hi] = std::minmax_element(e.plan_ms.begin(), e.plan_ms.end());
    const double mean =
        std::accumulate(e.plan_ms.begin(), e.plan_ms.end(), 0.0) / static_cast<double>(e.plan_ms.size());
    const int dec = *hi < 1.0 ? 3 : 1;
    stats.push_back(e.planner + threads_note(e) + ": min " + detail::fmt(*lo, dec) + "  mean " + detail::fmt(mean, dec) +
                    "  max " + detail::fmt(*hi, dec) + " ms  (" + std::to_string(e.plan_ms.size()) +
                    " plans)");
    b.add(e.plan_t_s, e.plan_ms);
  }
  stats.push_back("paper (i9-10980HK, 8 threads): min 3.1  mean 8.1  max 23.3 ms");
  SeriesStyle mean_style = st.statistic;
  mean_style.line = LineStyle::kDashed;
  mean_style.colour = st.text;
  SeriesStyle ext_style = st.statistic;
  if (first < d.egos.size()) {
    c.add_legend_line("mean (" + d.egos[first].planner + ")", mean_style);
    c.add_legend_line("min / max (" + d.egos[first].planner + ")", ext_style);
  }
  b.add_y(0.0);
  const ViewLimits& vl = detail::view_of(view, 0);
  DataBounds::Fitted f = b.fit(vl.x, vl.y, 0.02, 0.05);
  if (!vl.y) {
    f.y.lo = 0.0;
    f.y.hi += 0.25 * f.y.span();  // room for the statistics box
  }
  c.begin(f);
  if (first < d.egos.size()) {
    const EgoTrack& e = d.egos[first];
    const auto [lo, hi] = std::minmax_element(e.plan_ms.begin(), e.plan_ms.end());
    const double mean =
        std::accumulate(e.plan_ms.begin(), e.plan_ms.end(), 0.0) / static_cast<double>(e.plan_ms.size());
    c.hline(*lo, ext_style);
    c.hline(*hi, ext_style);
    c.hline(mean, mean_style);
  }
  for (std::size_t i = d.egos.size(); i-- > 0;) {
    if (d.egos[i].plan_ms.empty()) continue;
    SeriesStyle s = ego_style(st, d, i);
    s.width_px = 2.0f;
    s.marker_px = 5.0f;
    s.marker_spacing_px = 160.0f;
    c.line(d.egos[i].plan_t_s, d.egos[i].plan_ms, s, detail::marker_phase(i));
  }
  c.corner_text(stats);
  c.end();
  return {{c.map()}};
}

}  // namespace merge::render
