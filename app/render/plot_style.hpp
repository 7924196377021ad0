#pragma once
// Colours, fonts and sizes of the plots. The palette is Okabe-Ito (colour-blind safe, apart in
// greyscale print when combined with the line styles and markers below).
#include <cstdint>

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

namespace okabe_ito {
inline constexpr std::uint32_t kBlack = rgba(0, 0, 0);
inline constexpr std::uint32_t kOrange = rgba(230, 159, 0);
inline constexpr std::uint32_t kSkyBlue = rgba(86, 180, 233);
inline constexpr std::uint32_t kBluishGreen = rgba(0, 158, 115);
inline constexpr std::uint32_t kYellow = rgba(240, 228, 66);
inline constexpr std::uint32_t kBlue = rgba(0, 114, 178);
inline constexpr std::uint32_t kVermillion = rgba(213, 94, 0);
inline constexpr std::uint32_t kReddishPurple = rgba(204, 121, 167);
}  // namespace okabe_ito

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
/// without colour.
struct SeriesStyle {
  std::uint32_t colour = okabe_ito::kBlack;
  float width_px = 2.5f;
  LineStyle line = LineStyle::kSolid;
  Marker marker = Marker::kNone;
  float marker_px = 7.0f;          // marker half-size
  float marker_spacing_px = 90.0f; // distance between markers along the line
};

struct PlotStyle {
  Fonts fonts;
  float scale = 1.0f;  // multiplies every size below (1 = designed for 1600x900)
  std::uint32_t background = rgba(255, 255, 255);
  std::uint32_t plot_background = rgba(255, 255, 255);
  std::uint32_t text = rgba(20, 20, 20);
  std::uint32_t axis = rgba(40, 40, 40);
  std::uint32_t grid = rgba(215, 215, 215);
  float axis_px = 1.5f, grid_px = 1.0f, tick_len_px = 7.0f, pad_px = 10.0f;

  // Series roles.
  SeriesStyle ego_dmdp{okabe_ito::kBlue, 3.5f, LineStyle::kSolid, Marker::kCircle};
  SeriesStyle ego_idm{okabe_ito::kVermillion, 3.5f, LineStyle::kDashed, Marker::kSquare};
  SeriesStyle ego_other{okabe_ito::kBluishGreen, 3.5f, LineStyle::kDashDot, Marker::kTriangle};
  SeriesStyle vehicle{rgba(60, 60, 60), 2.0f, LineStyle::kSolid, Marker::kNone};
  std::uint32_t prohibited_fill = with_alpha(okabe_ito::kReddishPurple, 150);
  std::uint32_t caution_fill = with_alpha(okabe_ito::kYellow, 140);
  SeriesStyle merge_point{okabe_ito::kBluishGreen, 2.5f, LineStyle::kDashDot, Marker::kNone};
  SeriesStyle limit{okabe_ito::kBlack, 2.5f, LineStyle::kDashed, Marker::kNone};
  SeriesStyle unsafe{rgba(215, 0, 0), 0.0f, LineStyle::kSolid, Marker::kCross, 6.0f};  // unsafe steps
  SeriesStyle statistic{rgba(90, 90, 90), 2.0f, LineStyle::kDotted, Marker::kNone};

  /// The style of the ego's series number `index` (0 = first planner), by planner name.
  SeriesStyle ego(int index, const char* planner_name) const;
  /// The style of vehicle number `index`: grey lines with different dash patterns.
  SeriesStyle vehicle_line(int index) const;
};

}  // namespace merge::render
