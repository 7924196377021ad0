// Figure 4: acceleration and jerk over time, with their limits (two stacked panels).
#include <algorithm>

#include "render/figure_common.hpp"

namespace merge::render {

using detail::ego_style;

namespace {

// A baseline's emergency braking can have jerks of ~100 m/s^3, which would flatten every other
// curve: unless a view is given, the jerk axis stops at 4 j_max; returns what it leaves out.
std::vector<std::string> clip_jerk_axis(const FigureData& d, const ViewLimits& vj,
                                        DataBounds::Fitted* fj) {
  std::vector<std::string> beyond;
  const double j_view = 4.0 * d.j_max_mps3;
  if (vj.y || d.j_max_mps3 <= 0 || (fj->y.lo >= -j_view * 1.08 && fj->y.hi <= j_view * 1.08))
    return beyond;
  fj->y = {std::max(fj->y.lo, -j_view * 1.08), std::min(fj->y.hi, j_view * 1.08)};
  for (const auto& e : d.egos) {
    if (e.j_mps3.empty()) continue;
    const auto [lo, hi] = std::minmax_element(e.j_mps3.begin(), e.j_mps3.end());
    if (*lo < fj->y.lo || *hi > fj->y.hi)
      beyond.push_back(e.planner + " jerk leaves the view: min " + detail::fmt(*lo, 1) +
                       ", max " + detail::fmt(*hi, 1) + " m/s\xC2\xB3");
  }
  return beyond;
}

// The jerk holds over each control period: its curve as steps.
void jerk_steps(const EgoTrack& e, std::vector<double>* ts, std::vector<double>* js) {
  for (std::size_t k = 0; k < e.t_s.size() && k < e.j_mps3.size(); ++k) {
    ts->push_back(e.t_s[k]);
    js->push_back(e.j_mps3[k]);
    if (k + 1 < e.t_s.size()) {
      ts->push_back(e.t_s[k + 1]);
      js->push_back(e.j_mps3[k]);
    }
  }
}

// Both panels' axes, ranges and legends; the two share one time axis, left margin and legend.
void set_up_panels(PlotCanvas& top, PlotCanvas& bottom, const FigureData& d, const PlotStyle& st) {
  top.set_title(detail::title_of(FigureKind::kAccelJerk, d));
  top.set_y_label("accel. a [m/s\xC2\xB2]");
  bottom.set_y_label("jerk j [m/s\xC2\xB3]");
  bottom.set_x_label("time t [s]");
  top.set_x_tick_labels(false);
  for (std::size_t i = 0; i < d.egos.size(); ++i) {
    top.add_legend_line(ego_series_name(d.egos[i]), ego_style(st, d, i));
    bottom.add_legend_line(ego_series_name(d.egos[i]), ego_style(st, d, i));
  }
  top.add_legend_line("limit \xC2\xB1" + detail::fmt(d.a_max_mps2, 1) + " m/s\xC2\xB2", st.limit);
  bottom.add_legend_line("limit \xC2\xB1" + detail::fmt(d.j_max_mps3, 1) + " m/s\xC2\xB3", st.limit);
}

}  // namespace

FigureLayout plot_accel_jerk(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                             const PlotStyle& st, const FigureView& view) {
  const float split = std::round(min.y + (max.y - min.y) * 0.5f);
  PlotCanvas top(dl, min, ImVec2(max.x, split), st);
  PlotCanvas bottom(dl, ImVec2(min.x, split), max, st);
  set_up_panels(top, bottom, d, st);
  DataBounds ba, bj;
  detail::add_time_range(ba, d);
  detail::add_time_range(bj, d);
  for (const auto& e : d.egos) {
    detail::add_all_y(ba, e.a_mps2);
    detail::add_all_y(bj, e.j_mps3);
  }
  ba.add_y(d.a_max_mps2);
  ba.add_y(-d.a_max_mps2);
  bj.add_y(d.j_max_mps3);
  bj.add_y(-d.j_max_mps3);
  const ViewLimits& va = detail::view_of(view, 0);
  const ViewLimits& vj = detail::view_of(view, 1);
  DataBounds::Fitted fa = ba.fit(va.x, va.y, 0.02, 0.08);
  DataBounds::Fitted fj = bj.fit(vj.x ? vj.x : va.x, vj.y, 0.02, 0.08);
  fj.x = fa.x;  // one shared time axis
  const std::vector<std::string> beyond = clip_jerk_axis(d, vj, &fj);
  const float left = std::max(top.needed_left_margin(fa.y), bottom.needed_left_margin(fj.y));
  const float legend = std::max(top.needed_legend_width(), bottom.needed_legend_width());
  top.set_left_margin(left);
  bottom.set_left_margin(left);
  top.set_legend_width(legend);
  bottom.set_legend_width(legend);

  top.begin(fa);
  top.hline(d.a_max_mps2, st.limit);
  top.hline(-d.a_max_mps2, st.limit);
  for (std::size_t i = d.egos.size(); i-- > 0;)
    top.line(d.egos[i].t_s, d.egos[i].a_mps2, ego_style(st, d, i), detail::marker_phase(i));
  top.end();

  bottom.begin(fj);
  bottom.hline(d.j_max_mps3, st.limit);
  bottom.hline(-d.j_max_mps3, st.limit);
  for (std::size_t i = d.egos.size(); i-- > 0;) {
    std::vector<double> ts, js;
    jerk_steps(d.egos[i], &ts, &js);
    bottom.line(ts, js, ego_style(st, d, i), detail::marker_phase(i));
  }
  bottom.corner_text(beyond);
  bottom.end();
  return {{top.map(), bottom.map()}};
}

}  // namespace merge::render
