#pragma once
// The six figures of a run. Each draws into a rectangle of any ImDrawList (the offscreen
// renderer's background list, or a GUI window's list) and returns the axis mapping of its panels
// so that callers can map data to pixels (tests) or pixels to data (GUI hover readouts).
#include <imgui.h>

#include <optional>
#include <string>
#include <vector>

#include "render/figure_data.hpp"
#include "render/plot_canvas.hpp"
#include "render/plot_style.hpp"

namespace merge::render {

enum class FigureKind {
  kPositionTime,      // "position":     l(t) of the egos, vehicles and zones (paper Figs. 3, 6)
  kVelocityTime,      // "velocity":     v(t) of the egos and vehicles (Fig. 7)
  kVelocityPosition,  // "speed-limit":  v(l) with v_max(l) and the prohibited region (Fig. 2)
  kAccelJerk,         // "accel-jerk":   a(t) and j(t) with their limits
  kValueMap,          // "value-map":    best value over (t, l) of one plan (Fig. 9)
  kCalcTime,          // "calc-time":    calculation time per re-plan (Table 1)
};
inline constexpr FigureKind kAllFigures[] = {
    FigureKind::kPositionTime, FigureKind::kVelocityTime, FigureKind::kVelocityPosition,
    FigureKind::kAccelJerk,    FigureKind::kValueMap,     FigureKind::kCalcTime};

const char* figure_name(FigureKind k);   // the stable short name above
const char* figure_title(FigureKind k);  // "Position over time"
std::optional<FigureKind> figure_from_name(const std::string& name);

/// What a figure drew: one AxisMap per panel (accel-jerk: [0] acceleration, [1] jerk).
struct FigureLayout {
  std::vector<AxisMap> panels;
};

/// Per-panel view ranges (nullopt = auto-fit). accel-jerk uses views[0] and views[1].
struct FigureView {
  std::vector<ViewLimits> panels;
  const ViewLimits& panel(std::size_t i) const;
};

/// Dispatches on the kind.
FigureLayout plot_figure(FigureKind k, ImDrawList* dl, ImVec2 min, ImVec2 max,
                         const FigureData& d, const PlotStyle& style, const FigureView& view = {});

/// Whether the data has what the figure needs (value-map: a value map; calc-time: plan times).
bool figure_available(FigureKind k, const FigureData& d);

/// The bins of the value map (best value per (t, l) cell, NaN where nothing is stored),
/// also used by tests to know where a value is drawn.
HeatGrid value_grid(const ValueMap& m, int max_rows = 400);

}  // namespace merge::render
