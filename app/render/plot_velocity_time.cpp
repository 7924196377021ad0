// Figure 2: velocity over time (paper Fig. 7).
#include "render/figure_common.hpp"

namespace merge::render {

FigureLayout plot_velocity_time(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                                const PlotStyle& st, const FigureView& view) {
  PlotCanvas c(dl, min, max, st);
  detail::set_up_figure(c, FigureKind::kVelocityTime, d, st, "time t [s]", "velocity v [" + st.speed_unit + "]");
  c.set_y_scale(st.speed_scale);
  detail::add_vehicle_legend(c, st, d);
  const bool has_vmax = !d.egos.empty() && !d.egos.front().v_max_mps.empty();
  SeriesStyle vmax = st.limit;
  vmax.width_px = 2.0f;
  if (has_vmax) c.add_legend_line(speed_limit_series_name(d.egos.front()), vmax);
  detail::add_merge_legend(c, st, d);

  DataBounds b;
  detail::add_time_range(b, d);
  for (const auto& e : d.egos) detail::add_all_y(b, e.v_mps);
  for (const auto& v : d.vehicles) detail::add_all_y(b, v.v_mps);
  if (has_vmax) detail::add_all_y(b, d.egos.front().v_max_mps);
  const ViewLimits& vl = detail::view_of(view, 0);
  c.begin(b.fit(vl.x, vl.y, 0.02, 0.08));

  if (has_vmax) c.line(d.egos.front().t_s, d.egos.front().v_max_mps, vmax);
  for (std::size_t i = 0; i < d.vehicles.size(); ++i)
    c.line(d.vehicles[i].t_s, d.vehicles[i].v_mps, detail::vehicle_style(st, d, i));
  detail::ego_speeds(c, st, d, detail::SpeedOver::kTime);
  c.end();
  return {{c.map()}};
}

}  // namespace merge::render
