#include "render/figure_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace merge::render {

double speed_limit_at(const std::vector<dmdp::SpeedLimitPoint>& pts, double l) {
  if (pts.empty()) return kNaN;
  if (l <= pts.front().l_m) return pts.front().v_mps;
  if (l >= pts.back().l_m) return pts.back().v_mps;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (l <= pts[i].l_m) {
      const double f = (l - pts[i - 1].l_m) / (pts[i].l_m - pts[i - 1].l_m);
      return pts[i - 1].v_mps + f * (pts[i].v_mps - pts[i - 1].v_mps);
    }
  return pts.back().v_mps;
}

SeriesStyle PlotStyle::ego(int index, const char* planner_name) const {
  std::string n = planner_name != nullptr ? planner_name : "";
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n.find("dmdp") != std::string::npos) return ego_dmdp;
  if (n.find("idm") != std::string::npos) return ego_idm;
  switch (index % 3) {
    case 0: return ego_dmdp;
    case 1: return ego_idm;
    default: return ego_other;
  }
}

SeriesStyle PlotStyle::vehicle_line(int index) const {
  SeriesStyle v = vehicle;
  static constexpr LineStyle kLines[] = {LineStyle::kSolid, LineStyle::kDashed, LineStyle::kDotted,
                                         LineStyle::kDashDot};
  static constexpr Marker kMarkers[] = {Marker::kNone, Marker::kDiamond, Marker::kCross,
                                        Marker::kTriangle};
  // Line and marker both cycle, the marker one step further every round of four lines: the
  // first 16 vehicles all look different.
  v.line = kLines[index % 4];
  v.marker = kMarkers[(index + index / 4) % 4];
  v.marker_px = 5.5f;
  v.marker_spacing_px = 140.0f;
  return v;
}

namespace {

// Each figure: its kind, file name, title and drawing function.
struct FigureEntry {
  FigureKind kind;
  const char* name;
  const char* title;
  PlotFunction* plot;
};
constexpr FigureEntry kFigures[] = {
    {FigureKind::kPositionTime, "position", "Position over time", plot_position_time},
    {FigureKind::kVelocityTime, "velocity", "Velocity over time", plot_velocity_time},
    {FigureKind::kVelocityPosition, "speed-limit", "Velocity over position and the speed limit",
     plot_velocity_position},
    {FigureKind::kAccelJerk, "accel-jerk", "Acceleration and jerk over time", plot_accel_jerk},
    {FigureKind::kValueMap, "value-map", "Value function of one plan", plot_value_map},
    {FigureKind::kCalcTime, "calc-time", "Calculation time per re-plan", plot_calc_time},
};

const FigureEntry* entry_of(FigureKind k) {
  for (const auto& f : kFigures)
    if (f.kind == k) return &f;
  return nullptr;
}

}  // namespace

const char* figure_name(FigureKind k) {
  const FigureEntry* f = entry_of(k);
  return f != nullptr ? f->name : "?";
}

const char* figure_title(FigureKind k) {
  const FigureEntry* f = entry_of(k);
  return f != nullptr ? f->title : "?";
}

std::optional<FigureKind> figure_from_name(const std::string& name) {
  for (FigureKind k : kAllFigures)
    if (name == figure_name(k)) return k;
  return std::nullopt;
}

const ViewLimits& FigureView::panel(std::size_t i) const {
  static const ViewLimits kAuto{};
  return i < panels.size() ? panels[i] : kAuto;
}

FigureLayout plot_figure(FigureKind k, ImDrawList* dl, ImVec2 min, ImVec2 max,
                         const FigureData& d, const PlotStyle& style, const FigureView& view) {
  const FigureEntry* f = entry_of(k);
  return f != nullptr ? f->plot(dl, min, max, d, style, view) : FigureLayout{};
}

bool figure_available(FigureKind k, const FigureData& d) {
  if (k == FigureKind::kValueMap) return d.has_value_map && !d.value_map.cells.empty();
  if (k == FigureKind::kCalcTime)
    return std::any_of(d.egos.begin(), d.egos.end(), [](const EgoTrack& e) { return !e.plan_ms.empty(); });
  return !d.egos.empty() || !d.vehicles.empty();
}

namespace detail {

SeriesStyle ego_style(const PlotStyle& st, const FigureData& d, std::size_t i) {
  SeriesStyle o = st.ego(static_cast<int>(i), d.egos[i].planner.c_str());
  if (d.egos[i].ghost) {  // a pinned result: the same colour, faint, dashed, no markers
    o.colour = with_alpha(o.colour, 120);
    o.line = LineStyle::kDashed;
    o.marker = Marker::kNone;
  }
  return o;
}

float marker_phase(std::size_t i) { return 20.0f + 30.0f * static_cast<float>(i); }

std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void add_all_y(DataBounds& b, const std::vector<double>& ys) {
  for (double y : ys) b.add_y(y);
}
void add_all_x(DataBounds& b, const std::vector<double>& xs) {
  for (double x : xs) b.add_x(x);
}
void add_time_range(DataBounds& b, const FigureData& d) {
  for (const auto& e : d.egos) add_all_x(b, e.t_s);
  for (const auto& v : d.vehicles) add_all_x(b, v.t_s);
}

std::string title_of(FigureKind kind, const FigureData& d) {
  return std::string(figure_title(kind)) + (d.scenario.empty() ? "" : " \xE2\x80\x94 " + d.scenario);
}

void set_title_and_labels(PlotCanvas& c, FigureKind kind, const FigureData& d,
                          const std::string& x_label, const std::string& y_label) {
  c.set_title(title_of(kind, d));
  c.set_x_label(x_label);
  c.set_y_label(y_label);
}

void set_up_figure(PlotCanvas& c, FigureKind kind, const FigureData& d, const PlotStyle& st,
                   const std::string& x_label, const std::string& y_label) {
  set_title_and_labels(c, kind, d, x_label, y_label);
  for (std::size_t i = 0; i < d.egos.size(); ++i)
    c.add_legend_line(ego_series_name(d.egos[i]), ego_style(st, d, i));
}

bool later_run(const VehicleTrack& v) { return v.run > 0; }

bool traffic_per_run(const FigureData& d) {
  return std::any_of(d.vehicles.begin(), d.vehicles.end(), later_run);
}

SeriesStyle vehicle_style(const PlotStyle& st, const FigureData& d, std::size_t i) {
  const VehicleTrack& v = d.vehicles[i];
  if (!later_run(v) || static_cast<std::size_t>(v.run) >= d.egos.size()) {
    SeriesStyle o = st.vehicle_line(static_cast<int>(i));
    if (!d.highlight_vehicle_id.empty() && v.id == d.highlight_vehicle_id) {
      o.colour = st.palette.black;  // the selected vehicle stands out everywhere
      o.width_px *= 3.0f;
    }
    return o;
  }
  SeriesStyle o = ego_style(st, d, static_cast<std::size_t>(v.run));
  o.colour = with_alpha(o.colour, 150);
  o.width_px = st.vehicle.width_px;
  o.line = LineStyle::kDashed;
  o.marker = Marker::kNone;
  return o;
}

void add_vehicle_legend(PlotCanvas& c, const PlotStyle& st, const FigureData& d) {
  const bool per_run = traffic_per_run(d);
  bool first_run_heading = false;
  std::vector<bool> run_listed(d.egos.size(), false);
  for (std::size_t i = 0; i < d.vehicles.size(); ++i) {
    const VehicleTrack& v = d.vehicles[i];
    if (!later_run(v)) {
      if (per_run && !first_run_heading && !d.egos.empty()) {
        SeriesStyle heading = st.vehicle;
        heading.marker = Marker::kNone;
        c.add_legend_line("vehicles of the " + d.egos.front().planner + " run:", heading);
        first_run_heading = true;
      }
      c.add_legend_line(v.name, vehicle_style(st, d, i));
      continue;
    }
    const auto r = static_cast<std::size_t>(v.run);
    if (r >= d.egos.size() || run_listed[r]) continue;
    run_listed[r] = true;
    c.add_legend_line("vehicles of the " + d.egos[r].planner + " run", vehicle_style(st, d, i));
  }
}

void add_merge_legend(PlotCanvas& c, const PlotStyle& st, const FigureData& d) {
  bool any_merge = false;
  for (const auto& e : d.egos) any_merge = any_merge || e.merged;
  if (any_merge)
    c.add_legend_line("merge (lane change)",
                      SeriesStyle{st.text, 0.0f, LineStyle::kSolid, Marker::kDiamond, 10.0f});
}

double speed_at_merge(const EgoTrack& e) {
  double v = e.v_mps.front();
  for (std::size_t k = 0; k < e.t_s.size(); ++k)
    if (e.t_s[k] <= e.merge_t_s + 1e-9) v = e.v_mps[k];
  return v;
}

void merge_marker(PlotCanvas& c, const PlotStyle& st, const FigureData& d, std::size_t i, double x,
                  double y) {
  c.marker(x, y, Marker::kDiamond, st.text, 11.0f);
  c.marker(x, y, Marker::kDiamond, ego_style(st, d, i).colour, 7.0f);
}

}  // namespace detail

void detail::ego_speeds(PlotCanvas& c, const PlotStyle& st, const FigureData& d, SpeedOver x) {
  const bool over_t = x == SpeedOver::kTime;
  for (std::size_t i = d.egos.size(); i-- > 0;)
    c.line(over_t ? d.egos[i].t_s : d.egos[i].l_m, d.egos[i].v_mps, ego_style(st, d, i),
           marker_phase(i));
  for (std::size_t i = 0; i < d.egos.size(); ++i) {
    const EgoTrack& e = d.egos[i];
    if (!e.merged || e.t_s.empty()) continue;
    merge_marker(c, st, d, i, over_t ? e.merge_t_s : e.merge_l_m, speed_at_merge(e));
  }
}

}  // namespace merge::render
