// Figure 1: position over time (paper Figs. 3 and 6).
#include "render/figure_common.hpp"

namespace merge::render {

using detail::ego_style;

FigureLayout plot_position_time(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                                const PlotStyle& st, const FigureView& view) {
  PlotCanvas c(dl, min, max, st);
  detail::set_up_figure(c, FigureKind::kPositionTime, d, st, "time t [s]", "position l [m]");
  detail::add_vehicle_legend(c, st, d);
  if (!d.vehicles.empty()) {
    c.add_legend_fill("prohibited zone", st.prohibited_fill);
    c.add_legend_fill("caution zone", st.caution_fill);
  }
  if (std::isfinite(d.merge_start_m)) c.add_legend_line("merge section start", st.merge_point);
  if (std::isfinite(d.lane_end_m)) c.add_legend_line("ramp end", st.limit);
  bool any_merge = false;
  for (const auto& e : d.egos) any_merge = any_merge || e.merged;
  if (any_merge) {
    SeriesStyle m{st.text, 0.0f, LineStyle::kSolid, Marker::kDiamond, 10.0f};
    c.add_legend_line("merge point (lane change)", m);
  }
  bool any_unsafe = false;
  for (const auto& e : d.egos) any_unsafe = any_unsafe || !e.unsafe_t_s.empty();
  if (any_unsafe) c.add_legend_line("UNSAFE (zone before merge, lane end, collision)", st.unsafe);

  DataBounds b;
  detail::add_time_range(b, d);
  for (const auto& e : d.egos) detail::add_all_y(b, e.l_m);
  for (const auto& v : d.vehicles) detail::add_all_y(b, v.l_m);
  if (std::isfinite(d.merge_start_m)) b.add_y(d.merge_start_m);
  if (std::isfinite(d.lane_end_m)) b.add_y(d.lane_end_m);
  const ViewLimits& vl = detail::view_of(view, 0);
  c.begin(b.fit(vl.x, vl.y));

  // Zones of the shared (or the first run's) vehicles; a later run's traffic as lines only.
  for (const auto& v : d.vehicles) {
    if (detail::later_run(v)) continue;
    c.band(v.t_s, v.cr_m, v.pr_m, st.caution_fill);
    c.band(v.t_s, v.pf_m, v.cf_m, st.caution_fill);
  }
  for (const auto& v : d.vehicles)
    if (!detail::later_run(v)) c.band(v.t_s, v.pr_m, v.pf_m, st.prohibited_fill);
  for (std::size_t i = 0; i < d.vehicles.size(); ++i)
    c.line(d.vehicles[i].t_s, d.vehicles[i].l_m, detail::vehicle_style(st, d, i));
  if (std::isfinite(d.merge_start_m)) c.hline(d.merge_start_m, st.merge_point);
  if (std::isfinite(d.lane_end_m)) c.hline(d.lane_end_m, st.limit);
  for (std::size_t i = d.egos.size(); i-- > 0;)
    c.line(d.egos[i].t_s, d.egos[i].l_m, ego_style(st, d, i), detail::marker_phase(i));
  for (const EgoTrack& e : d.egos)
    for (std::size_t k = 0; k < e.unsafe_t_s.size(); ++k)
      c.marker(e.unsafe_t_s[k], e.unsafe_l_m[k], st.unsafe.marker, st.unsafe.colour, st.unsafe.marker_px);
  // The merge points are marked on the lines; their times and positions go in the top-left
  // corner (early and far ahead: no line passes there), where they cover nothing.
  std::vector<std::string> merges;
  for (std::size_t i = 0; i < d.egos.size(); ++i) {
    const EgoTrack& e = d.egos[i];
    if (!e.merged) continue;
    detail::merge_marker(c, st, d, i, e.merge_t_s, e.merge_l_m);
    merges.push_back(e.planner + " merges: " + detail::fmt(e.merge_t_s, 1) + " s, " +
                     detail::fmt(e.merge_l_m, 0) + " m");
  }
  c.corner_text(merges);
  c.end();
  return {{c.map()}};
}

}  // namespace merge::render
