#pragma once
// Colours, fonts and sizes of the plots, shared by the PNG figures and the GUI. The colours and
// sizes come from the theme file assets/theme.json (render/theme.hpp), their one definition;
// the fonts from assets/fonts.json (render/plot_fonts.hpp).
#include <cstdint>
#include <string>

struct ImFont;

namespace merge::render {

/// Packs r, g, b, a the way ImGui's ImU32 colours do (IM_COL32).
constexpr std::uint32_t rgba(std::uint8_t r, std::uint8_t g, std::uint8_t b,
                             std::uint8_t a = 255) {
  return (std::uint32_t{a} << 24) | (std::uint32_t{b} << 16) | (std::uint32_t{g} << 8) |
         std::uint32_t{r};
}
constexpr std::uint32_t with_alpha(std::uint32_t c, std::uint8_t a) {
  return (c & 0x00FFFFFFu) | (std::uint32_t{a} << 24);
}

/// The named colours of the theme (assets/theme.json, "palette"): Okabe-Ito, colour-blind safe,
/// apart in greyscale print when combined with the line styles and markers below.
struct Palette {
  std::uint32_t black = 0, orange = 0, sky_blue = 0, bluish_green = 0, yellow = 0, blue = 0,
                vermillion = 0, reddish_purple = 0;
};

/// Font handles and the pixel sizes to draw them at. A null font means "ImGui's current font".
struct Fonts {
  ImFont* tick = nullptr;    // tick labels, legend, annotations
  ImFont* label = nullptr;   // axis labels
  ImFont* title = nullptr;   // figure title (bold)
  float tick_px = 18, label_px = 20, title_px = 24;
};

enum class LineStyle { kSolid, kDashed, kDotted, kDashDot };
enum class Marker { kNone, kCircle, kSquare, kTriangle, kDiamond, kCross };

/// How a series looks: the three attributes differ between series so that they stay apart
/// without colour. Line style, marker and marker sizes default as below when the theme omits them.
struct SeriesStyle {
  std::uint32_t colour = 0;
  float width_px = 0;
  LineStyle line = LineStyle::kSolid;
  Marker marker = Marker::kNone;
  float marker_px = 7.0f;          // marker half-size
  float marker_spacing_px = 90.0f; // distance between markers along the line
};

/// Every colour and size of a plot. A default-constructed style is all zeros (black, invisible
/// lines): load the theme (render/theme.hpp) to get the real one.
struct PlotStyle {
  Fonts fonts;
  float scale = 1.0f;  // multiplies every size below (1 = designed for 1600x900)
  Palette palette;
  std::uint32_t background = 0;
  std::uint32_t plot_background = 0;
  std::uint32_t text = 0;
  std::uint32_t axis = 0;
  std::uint32_t grid = 0;
  std::uint32_t marker_edge = 0;  // the outline of markers
  float axis_px = 0, grid_px = 0, tick_len_px = 0, pad_px = 0;
  /// Speed axes are labelled in this unit: v [m/s] * speed_scale (the data stay in m/s).
  double speed_scale = 1.0;
  std::string speed_unit = "m/s";

  // Series roles.
  SeriesStyle ego_dmdp, ego_idm, ego_other, vehicle;
  SeriesStyle merge_point, limit, statistic;
  SeriesStyle unsafe;  // the markers of unsafe steps (a zone before the merge, a collision)
  std::uint32_t prohibited_fill = 0;
  std::uint32_t caution_fill = 0;
  // The value-map figure: the optimal trajectory over the heat map, its halo, the zone bounds,
  // and the fills of zero values and of unreachable cells.
  SeriesStyle value_trajectory, value_halo, value_prohibited, value_caution;
  std::uint32_t value_zero_fill = 0;
  std::uint32_t value_unreachable_fill = 0;

  /// The style of the ego's series number `index` (0 = first planner), by planner name.
  SeriesStyle ego(int index, const char* planner_name) const;
  /// The style of vehicle number `index`: grey lines with different dash patterns.
  SeriesStyle vehicle_line(int index) const;
};

}  // namespace merge::render
