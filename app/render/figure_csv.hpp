#pragma once
// The data of a figure as CSV, for spreadsheets and other plotting tools: long form, one point a
// row, `series,<x>,<y>` with the axes' quantities and units in the header ("t_s,l_m").
#include <string>

#include "render/figure_data.hpp"
#include "render/figures.hpp"

namespace merge::render {

/// Every series the figure `kind` draws from `d` (egos, vehicles, the limit, plan times, value
/// cells), in drawing order; absent samples (NaN) are left out. "" when the figure has no data.
std::string figure_csv(FigureKind kind, const FigureData& d);

}  // namespace merge::render
