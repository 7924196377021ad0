// Figure 3: velocity over position with the speed limit v_max(l) and the prohibited region above
// it (paper Fig. 2).
#include "render/figure_common.hpp"

#include <algorithm>

namespace merge::render {

FigureLayout plot_velocity_position(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                                    const PlotStyle& st, const FigureView& view) {
  PlotCanvas c(dl, min, max, st);
  detail::set_up_figure(c, FigureKind::kVelocityPosition, d, st, "position l [m]",
                        "velocity v [" + st.speed_unit + "]");
  c.set_y_scale(st.speed_scale);
  const bool has_limit = !d.speed_limit.empty();
  if (has_limit) {
    c.add_legend_line("ramp speed limit v_max(l)", st.limit);
    c.add_legend_fill("prohibited: v > v_max(l)", st.prohibited_fill);
  }
  SeriesStyle target = st.limit;
  target.line = LineStyle::kDotted;
  target.width_px = 2.5f;
  if (std::isfinite(d.target_lane_speed_limit_mps))
    c.add_legend_line("target-lane limit (after merge)", target);
  if (std::isfinite(d.merge_start_m)) c.add_legend_line("merge section start", st.merge_point);
  SeriesStyle lane_end = st.statistic;
  lane_end.line = LineStyle::kDashed;
  if (std::isfinite(d.lane_end_m)) c.add_legend_line("ramp end", lane_end);
  detail::add_merge_legend(c, st, d);

  DataBounds b;
  for (const auto& e : d.egos) b.add(e.l_m, e.v_mps);
  for (const auto& p : d.speed_limit) b.add_y(p.v_mps);
  if (std::isfinite(d.target_lane_speed_limit_mps)) b.add_y(d.target_lane_speed_limit_mps);
  if (std::isfinite(d.lane_end_m)) b.add_x(d.lane_end_m);
  const ViewLimits& vl = detail::view_of(view, 0);
  DataBounds::Fitted f = b.fit(vl.x, vl.y, 0.02, 0.06);
  if (!vl.y) f.y.hi += 0.12 * f.y.span();  // room for the prohibited band above the limit
  c.begin(f);

  if (has_limit) {
    // v_max(l) sampled over the view (exact at the control points).
    std::vector<double> ls, vs;
    ls.push_back(f.x.lo);
    for (const auto& p : d.speed_limit)
      if (p.l_m > f.x.lo && p.l_m < f.x.hi) ls.push_back(p.l_m);
    ls.push_back(f.x.hi);
    for (double l : ls) vs.push_back(speed_limit_at(d.speed_limit, l));
    c.fill_above(ls, vs, f.y.hi, st.prohibited_fill);
    c.line(ls, vs, st.limit);
  }
  if (std::isfinite(d.target_lane_speed_limit_mps)) c.hline(d.target_lane_speed_limit_mps, target);
  if (std::isfinite(d.merge_start_m)) c.vline(d.merge_start_m, st.merge_point);
  if (std::isfinite(d.lane_end_m)) c.vline(d.lane_end_m, lane_end);
  detail::ego_speeds(c, st, d, detail::SpeedOver::kPosition);
  c.end();
  return {{c.map()}};
}

}  // namespace merge::render
