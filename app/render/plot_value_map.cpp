// Figure 5: the value function of one plan (paper Fig. 9, "intermediate result"): the best value
// over acceleration and speed at every (time, position), the zones, the optimal trajectory.
#include <algorithm>
#include <cmath>

#include "render/figure_common.hpp"

namespace merge::render {

HeatGrid value_grid(const ValueMap& m, int max_rows) {
  HeatGrid g;
  if (m.cells.empty()) return g;
  double t_hi = 0, l_lo = 1e300, l_hi = -1e300;
  for (const auto& c : m.cells) {
    t_hi = std::max(t_hi, c.t_s);
    l_lo = std::min(l_lo, c.l_m);
    l_hi = std::max(l_hi, c.l_m);
  }
  const double dt = m.dt_s > 0 ? m.dt_s : 1.0;
  const double cell = m.cell_m > 0 ? m.cell_m : 1.0;
  g.nx = static_cast<int>(std::lround(t_hi / dt)) + 1;
  g.x0 = -0.5 * dt;
  g.dx = dt;
  const double rows_exact = (l_hi - l_lo) / cell + 1.0;
  const int merge = std::max(1, static_cast<int>(std::ceil(rows_exact / std::max(1, max_rows))));
  g.dy = cell * merge;
  g.y0 = l_lo - 0.5 * cell;
  g.ny = std::max(1, static_cast<int>(std::ceil((l_hi - l_lo + cell) / g.dy - 1e-9)));
  g.value.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny), kNaN);
  for (const auto& c : m.cells) {
    const int i = std::clamp(static_cast<int>(std::lround(c.t_s / dt)), 0, g.nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor((c.l_m - g.y0) / g.dy)), 0, g.ny - 1);
    double& v = g.value[static_cast<std::size_t>(j * g.nx + i)];
    v = std::isfinite(v) ? std::max(v, c.value) : c.value;
  }
  return g;
}

namespace {

void add_legend(PlotCanvas& c, const ValueMap& m, const FigureData& d, const PlotStyle& st) {
  c.add_legend_line("optimal trajectory", st.value_trajectory);
  if (!m.zones.empty()) {
    c.add_legend_line("prohibited-zone bounds", st.value_prohibited);
    c.add_legend_line("caution-zone bounds", st.value_caution);
  }
  if (std::isfinite(d.merge_start_m)) c.add_legend_line("zones act from here", st.merge_point);
  c.add_legend_fill("V = 0: every sequence", st.value_zero_fill);
  c.add_legend_fill("  ends prohibited", 0);
  c.add_legend_fill("white: not reachable", st.value_unreachable_fill);
}

// The colour scale spans the positive values (zeros have their own grey), so that the
// differences between the gaps stay visible; its low end is rounded down to a tick.
Range colour_scale(const HeatGrid& g) {
  double vmax = 0, vmin = 1e300;
  for (double v : g.value)
    if (std::isfinite(v) && v > 0) {
      vmax = std::max(vmax, v);
      vmin = std::min(vmin, v);
    }
  if (vmax <= 0) vmax = 1;
  if (vmin >= vmax) vmin = 0;
  double step = 1;
  nice_ticks({vmin, vmax}, 6, &step);
  return {std::floor(vmin / step) * step, vmax};
}

// The zones' bounds where they act (l >= merge start), each named on the side away from the
// trajectory (out of the gap).
void draw_zones(PlotCanvas& c, const ValueMap& m, const FigureData& d, const PlotStyle& st) {
  const double from = std::isfinite(d.merge_start_m) ? d.merge_start_m : -1e300;
  auto acting = [&](const std::vector<double>& ls) {
    std::vector<double> out(ls);
    for (double& l : out)
      if (l < from) l = kNaN;
    return out;
  };
  if (std::isfinite(d.merge_start_m)) c.hline(d.merge_start_m, st.merge_point);
  for (const auto& z : m.zones) {
    c.line(z.t_s, acting(z.cr_m), st.value_caution);
    c.line(z.t_s, acting(z.cf_m), st.value_caution);
    c.line(z.t_s, acting(z.pr_m), st.value_prohibited);
    c.line(z.t_s, acting(z.pf_m), st.value_prohibited);
    if (z.t_s.empty()) continue;
    const double mid = 0.5 * (z.pr_m.back() + z.pf_m.back());
    const bool plan_above = !m.plan.empty() && m.plan.back().l_m > mid;
    if (mid < from) continue;
    if (plan_above)
      c.annotate(z.t_s.back(), z.cr_m.back(), z.name, ImVec2(-12, 8));
    else
      c.annotate(z.t_s.back(), z.cf_m.back(), z.name, ImVec2(-12, -8));
  }
}

}  // namespace

FigureLayout plot_value_map(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                            const PlotStyle& st, const FigureView& view) {
  const ValueMap& m = d.value_map;
  PlotCanvas c(dl, min, max, st);
  c.set_title(std::string(figure_title(FigureKind::kValueMap)) + " (" + m.planner + ", t = " +
              detail::fmt(m.plan_t_s, 1) + " s" + (d.scenario.empty() ? "" : ", " + d.scenario) +
              ")");
  c.set_x_label("time since the plan's start [s]");
  c.set_y_label("position l [m]");
  add_legend(c, m, d, st);
  const HeatGrid g = value_grid(m);
  const Range scale = colour_scale(g);
  const std::string bar_label = "best value max over (a, v) of V";
  c.reserve_right(c.colour_bar_width(scale.lo, scale.hi, bar_label));
  DataBounds b;
  if (g.nx > 0) {
    b.add(g.x0, g.y0);
    b.add(g.x0 + g.nx * g.dx, g.y0 + g.ny * g.dy);
  }
  for (const auto& p : m.plan) b.add(p.t_s, p.l_m);
  const ViewLimits& vl = detail::view_of(view, 0);
  c.begin(b.fit(vl.x, vl.y, 0.0, 0.02));
  c.heat_map(g, scale.lo, scale.hi, st.value_zero_fill);
  draw_zones(c, m, d, st);
  std::vector<double> ts, ls;
  for (const auto& p : m.plan) {
    ts.push_back(p.t_s);
    ls.push_back(p.l_m);
  }
  c.line(ts, ls, st.value_halo);
  c.line(ts, ls, st.value_trajectory);
  c.colour_bar(scale.lo, scale.hi, bar_label);
  c.end();
  return {{c.map()}};
}

}  // namespace merge::render
