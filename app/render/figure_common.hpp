#pragma once
// Helpers shared by the figure files (internal to merge_render).
#include <string>
#include <vector>

#include "render/figures.hpp"

namespace merge::render {

/// Every figure is drawn by one function of this type (plot_*.cpp); plot_figure dispatches.
using PlotFunction = FigureLayout(ImDrawList* dl, ImVec2 min, ImVec2 max, const FigureData& d,
                                  const PlotStyle& style, const FigureView& view);
PlotFunction plot_position_time, plot_velocity_time, plot_velocity_position, plot_accel_jerk,
    plot_value_map, plot_calc_time;

}  // namespace merge::render

namespace merge::render::detail {

/// The ego series' styles, in track order.
SeriesStyle ego_style(const PlotStyle& st, const FigureData& d, std::size_t i);
/// Marker phase of series i so that markers of different series do not sit on top of each other.
float marker_phase(std::size_t i);
/// "12.3"
std::string fmt(double v, int decimals);
/// The view of panel i, or an empty (auto) one.
inline const ViewLimits& view_of(const FigureView& v, std::size_t i) { return v.panel(i); }
/// Adds every sample of a vector to a DataBounds axis.
void add_all_y(DataBounds& b, const std::vector<double>& ys);
void add_all_x(DataBounds& b, const std::vector<double>& xs);
/// The time range of all egos and vehicles.
void add_time_range(DataBounds& b, const FigureData& d);
/// The figure's title with the scenario's name: "Position over time — paper_scenario2".
std::string title_of(FigureKind kind, const FigureData& d);
/// That title and the axis labels.
void set_title_and_labels(PlotCanvas& c, FigureKind kind, const FigureData& d,
                          const std::string& x_label, const std::string& y_label);
/// The usual head of a single-panel figure: the title (with the scenario's name), the axis
/// labels and one legend line per ego, in track order.
void set_up_figure(PlotCanvas& c, FigureKind kind, const FigureData& d, const PlotStyle& st,
                   const std::string& x_label, const std::string& y_label);
/// A vehicle of a later run than the first (VehicleTrack::run > 0): reactive traffic that only
/// that run's ego saw.
bool later_run(const VehicleTrack& v);
/// Some vehicles are tied to a later run: each run has its own traffic.
bool traffic_per_run(const FigureData& d);
/// Vehicle i's line: the grey styles of the first run's (or shared) vehicles; a later run's
/// vehicles thin, dashed and lighter in that run's ego colour.
SeriesStyle vehicle_style(const PlotStyle& st, const FigureData& d, std::size_t i);
/// One legend line per shared or first-run vehicle, in their line styles (headed by "vehicles of
/// the DMDP run:" when the runs' traffic differs), and one per later run for its vehicles.
void add_vehicle_legend(PlotCanvas& c, const PlotStyle& st, const FigureData& d);
/// The legend entry of the merge markers (merge_marker), when any ego merged.
void add_merge_legend(PlotCanvas& c, const PlotStyle& st, const FigureData& d);
/// The ego's speed at its merge step (the last sample at or before merge_t_s).
double speed_at_merge(const EgoTrack& e);
/// The merge point of ego i at (x, y): a diamond in the ego's colour with a dark outline.
void merge_marker(PlotCanvas& c, const PlotStyle& st, const FigureData& d, std::size_t i, double x,
                  double y);

enum class SpeedOver { kTime, kPosition };
/// Each ego's speed over time or position (the first ego on top) with its merge marker.
void ego_speeds(PlotCanvas& c, const PlotStyle& st, const FigureData& d, SpeedOver x);

}  // namespace merge::render::detail
