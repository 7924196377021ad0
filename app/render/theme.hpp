#pragma once
// The plot theme: every colour and size of PlotStyle, read from assets/theme.json, the one
// definition the PNG figures and the GUI share. Format (every field required unless noted):
//
//   {"palette": {"black": "#000000", "orange": ..., "sky_blue", "bluish_green", "yellow",
//                "blue", "vermillion", "reddish_purple"},
//    "plot":    {"background", "plot_background", "text", "axis", "grid", "marker_edge": colour,
//                "axis_px", "grid_px", "tick_len_px", "pad_px": number},
//    "series":  {ROLE: {"colour": colour, "width_px": number, "line": "solid|dashed|dotted|
//                dash_dot" (default solid), "marker": "none|circle|square|triangle|diamond|
//                cross" (default none), "marker_px", "marker_spacing_px" (defaults 7, 90)}},
//    "fills":   {"prohibited", "caution", "value_zero", "value_unreachable": colour}}
//
// ROLE: ego_dmdp, ego_idm, ego_other, vehicle, merge_point, limit, statistic, unsafe, value_trajectory,
// value_halo, value_prohibited, value_caution. A colour is "#RRGGBB", "#RRGGBBAA", or a palette
// name optionally with an alpha: {"colour": "yellow", "alpha": 140}. Unknown fields are refused.
#include <filesystem>
#include <string>

#include "render/plot_style.hpp"

namespace merge::render {

/// Parses theme JSON text into *style (its fonts and scale untouched). Returns false and sets
/// *error ("/series/ego_idm/line: unknown line style \"dash\"") on any problem.
bool parse_theme(const std::string& json_text, PlotStyle* style, std::string* error);

/// Reads and parses a theme file; errors name the file.
bool load_theme(const std::filesystem::path& file, PlotStyle* style, std::string* error);

}  // namespace merge::render
