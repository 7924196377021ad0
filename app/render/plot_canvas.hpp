#pragma once
// A small plot library on ImDrawList, shared by `merge-studio render` (offscreen) and the GUI:
// axes with nice ticks, grid, units, title, an outside legend, lines with dash patterns and
// markers, bands, filled polygons, heat maps with a colour bar, and the data -> pixel mapping that
// tests (and the GUI's hover readouts) can call.
//
//   PlotCanvas c(draw_list, rect_min, rect_max, style);
//   c.set_title("Position over time");
//   c.set_x_label("time t [s]");  c.set_y_label("position l [m]");
//   c.add_legend_line("ego (DMDP)", style.ego_dmdp);       // legend entries first: they size
//   DataBounds b; b.add(ts, ls);                            // the layout
//   c.begin(b.fit(view.x, view.y));   // view ranges from the GUI, or auto-fit (nullopt)
//   c.line(ts, ls, style.ego_dmdp);
//   c.end();                          // legend and frame on top
//   ImVec2 p = c.map().to_pixel(t, l);
#include <imgui.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "render/plot_style.hpp"

namespace merge::render {

struct Range {
  double lo = 0.0, hi = 1.0;
  double span() const { return hi - lo; }
  bool valid() const;  // finite and lo < hi
};

/// A view range per axis: nullopt = fit to the data.
struct ViewLimits {
  std::optional<Range> x, y;
};

/// Collects the extent of the data to auto-fit the limits.
class DataBounds {
 public:
  void add_x(double x);
  void add_y(double y);
  void add(double x, double y) { add_x(x); add_y(y); }
  void add(std::span<const double> xs, std::span<const double> ys);
  bool has_x() const { return x_lo_ <= x_hi_; }
  bool has_y() const { return y_lo_ <= y_hi_; }
  /// The view: the given ranges where set, else the data extent padded by `pad` of its span on
  /// each side (an empty or degenerate extent becomes a unit range around it).
  struct Fitted { Range x, y; };
  Fitted fit(const std::optional<Range>& x, const std::optional<Range>& y, double pad_x = 0.02,
             double pad_y = 0.04) const;

 private:
  double x_lo_ = 1e300, x_hi_ = -1e300, y_lo_ = 1e300, y_hi_ = -1e300;
};

/// data -> pixel for one plot area (pixel y grows downwards, data y upwards).
struct AxisMap {
  ImVec2 min{0, 0}, max{1, 1};  // plot area in pixels
  Range x, y;                   // data limits shown
  ImVec2 to_pixel(double dx, double dy) const;
  double x_of(float px) const;
  double y_of(float py) const;
  bool inside(ImVec2 p) const {
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
  }
};

/// "Nice" tick positions (1, 2, 2.5, 5 x 10^n) inside r, about `target` of them.
std::vector<double> nice_ticks(const Range& r, int target, double* step = nullptr);
/// The label of tick value v for a tick step (enough decimals to tell ticks apart).
std::string format_tick(double v, double step);

struct LegendEntry {
  enum class Kind { kLine, kFill, kOutline };
  std::string text;
  Kind kind = Kind::kLine;
  SeriesStyle style;        // kLine, kOutline
  std::uint32_t fill = 0;   // kFill
};

/// A heat map on a regular grid of cells; NaN cells are not drawn.
struct HeatGrid {
  double x0 = 0, dx = 1;  // cell i covers [x0 + i*dx, x0 + (i+1)*dx)
  double y0 = 0, dy = 1;
  int nx = 0, ny = 0;
  std::vector<double> value;  // nx*ny, row j (y) after row j: value[j*nx + i]
  double at(int i, int j) const { return value[static_cast<std::size_t>(j * nx + i)]; }
};

/// Viridis (colour-blind safe, monotone in lightness), t in [0, 1].
std::uint32_t viridis(double t);

class PlotCanvas {
 public:
  PlotCanvas(ImDrawList* draw_list, ImVec2 rect_min, ImVec2 rect_max, const PlotStyle& style);

  void set_title(std::string title) { title_ = std::move(title); }
  void set_x_label(std::string label) { x_label_ = std::move(label); }
  void set_y_label(std::string label) { y_label_ = std::move(label); }
  /// The y axis's tick labels show data y * factor (another unit of the same quantity: km/h for
  /// data in m/s); the data, the map and the view stay in the data's unit. Default 1.
  void set_y_scale(double factor) { y_scale_ = factor; }
  /// After begin(): the y ticks drawn (data units) and their step (the labels' unit).
  const std::vector<double>& y_ticks() const { return yticks_; }
  double y_tick_step() const { return ystep_; }
  /// Hide the x tick labels and label (for the upper panel of a stacked figure).
  void set_x_tick_labels(bool on) { x_tick_labels_ = on; }
  /// Pixels kept free right of the plot area before the legend (a colour bar goes there).
  void reserve_right(float px) { reserve_right_ = px; }
  /// Forces the left margin (so stacked panels align); 0 = computed.
  void set_left_margin(float px) { left_margin_ = px; }
  /// Forces the legend column width (so stacked panels align); 0 = computed. A computed legend
  /// wider than 30 % of the canvas is drawn below the plot area instead, in columns, taking at
  /// most 40 % of the height the plot and the legend share (docs/figures.md, "Legends").
  void set_legend_width(float px) { legend_width_ = px; }

  void add_legend_line(std::string text, const SeriesStyle& s);
  void add_legend_fill(std::string text, std::uint32_t fill);
  void add_legend_outline(std::string text, const SeriesStyle& s);

  /// The margins this canvas needs (after labels and legend entries are set).
  float needed_left_margin(const Range& y) const;
  float needed_legend_width() const;

  /// Lays out the plot area for these limits and draws background, grid, ticks and labels.
  void begin(const DataBounds::Fitted& limits);
  void begin(const Range& x, const Range& y) { begin(DataBounds::Fitted{x, y}); }
  /// Draws the axis frame and the legend; ends clipping.
  void end();

  const AxisMap& map() const { return map_; }
  const PlotStyle& style() const { return style_; }
  ImDrawList* draw_list() const { return dl_; }
  ImVec2 rect_min() const { return rect_min_; }
  ImVec2 rect_max() const { return rect_max_; }

  // ---- Series (between begin and end; clipped to the plot area) ----
  void line(std::span<const double> xs, std::span<const double> ys, const SeriesStyle& s,
            float marker_phase_px = 0.0f);
  /// Filled band between lo(x) and hi(x) (no anti-aliasing, so translucent fills have no seams).
  void band(std::span<const double> xs, std::span<const double> lo, std::span<const double> hi,
            std::uint32_t fill);
  /// Filled region between y = curve(x) and y = top (data value; e.g. the top of the view).
  void fill_above(std::span<const double> xs, std::span<const double> curve, double top,
                  std::uint32_t fill);
  void hline(double y, const SeriesStyle& s);
  void vline(double x, const SeriesStyle& s);
  void marker(double x, double y, Marker m, std::uint32_t colour, float half_px);
  /// Heat map cells coloured by viridis((v - lo) / (hi - lo)); v exactly 0 uses zero_colour if
  /// it is non-zero.
  void heat_map(const HeatGrid& grid, double lo, double hi, std::uint32_t zero_colour = 0);
  /// Vertical colour bar right of the plot area (inside the reserved space).
  void colour_bar(double lo, double hi, const std::string& label);
  /// The width colour_bar needs (pass it to reserve_right before begin).
  float colour_bar_width(double lo, double hi, const std::string& label) const;
  /// Text at a data point, offset in pixels, with a translucent white box behind it.
  void annotate(double x, double y, const std::string& text, ImVec2 offset_px = {8, -8},
                std::uint32_t colour = 0);
  /// Text box at the top-left corner of the plot area (statistics).
  void corner_text(const std::vector<std::string>& lines);

 private:
  float s(float v) const { return v * style_.scale; }
  void draw_polyline_dashed(const std::vector<ImVec2>& pts, const SeriesStyle& st);
  void draw_markers(const std::vector<ImVec2>& pts, const SeriesStyle& st, float phase);
  // begin(): the plot area inside the margins and the ticks; grid; ticks and their labels
  // (returns the widest y tick label [px]); axis labels and title.
  void place_plot_area(const DataBounds::Fitted& limits);
  void draw_grid();
  float draw_ticks();
  void draw_axis_labels(float max_tick_w);
  void draw_legend();
  void draw_legend_swatch(const LegendEntry& e, ImVec2 a, ImVec2 b);

  ImDrawList* dl_;
  ImVec2 rect_min_, rect_max_;
  const PlotStyle& style_;
  std::string title_, x_label_, y_label_;
  bool x_tick_labels_ = true;
  float reserve_right_ = 0, left_margin_ = 0, legend_width_ = 0;
  std::vector<LegendEntry> legend_;
  AxisMap map_;
  std::vector<double> xticks_, yticks_;  // in data units
  double xstep_ = 1, ystep_ = 1;         // ystep_ in the labels' unit (y_scale_)
  double y_scale_ = 1;
  /// Nice y ticks over y in the labels' unit, returned in data units.
  std::vector<double> y_ticks_of(const Range& y, int target, double* step) const;
  bool clipping_ = false;
  // A legend wider than kMaxLegendShare of the canvas goes below the plot, in columns, and takes
  // at most kMaxLegendBelowShare of the height of the plot and the legend together: closer rows,
  // then more, narrower columns (their text shortened) where its rows would take more.
  static constexpr float kMaxLegendShare = 0.3f;
  static constexpr float kMaxLegendBelowShare = 0.4f;
  bool legend_below_ = false;
  int legend_columns_ = 1, legend_rows_ = 1;  // below the plot
  float legend_row_below_ = 0;                 // [px] the rows' spacing below the plot
  float legend_row_px() const;
  /// [px] The legend's width beside the plot, or 0 when it goes below it (laid out for a plot
  /// and legend `plot_h` high together).
  float place_legend(float plot_h);
  void lay_out_legend_below(float column_w, float plot_h);
  float legend_below_height() const;  // [px] of the legend below the plot (0 beside it)
  void draw_legend_below();
  void draw_legend_beside();
};

/// Draws text with a font of the style (null = current font) at `px` size.
ImVec2 text_size(ImFont* font, float px, const std::string& text);
/// The text, or as much of it as fits `max_w` [px] followed by an ellipsis (nothing when not
/// even the ellipsis fits); cut between UTF-8 characters.
std::string fitted_text(ImFont* font, float px, const std::string& text, float max_w);
/// [px] How far a band's edge may lie from the straight edge of the quad drawn instead of it:
/// a band (a zone over time) sampled once a control period is mostly straight on screen, and
/// each sample dropped saves the rasteriser two triangles. (Strokes keep their samples: the
/// software rasteriser draws a long thin diagonal triangle slower than many short ones.)
constexpr float kBandSimplifyPx = 0.05f;

/// The indices of the points a polyline `a` (and, when given, `b` of the same length, a band's
/// other edge) cannot do without: each point dropped lies within `tolerance_px` of the segment
/// between the kept points around it, in a and in b; a kept point is at most 16 points after
/// the one before. The first and last points are always kept.
std::vector<std::size_t> kept_points(const std::vector<ImVec2>& a, const std::vector<ImVec2>* b,
                                     float tolerance_px);

void draw_text(ImDrawList* dl, ImFont* font, float px, ImVec2 pos, std::uint32_t colour,
               const std::string& text);
/// Text rotated 90 degrees counter-clockwise, centred at `centre`.
void draw_text_vertical(ImDrawList* dl, ImFont* font, float px, ImVec2 centre,
                        std::uint32_t colour, const std::string& text);

}  // namespace merge::render
