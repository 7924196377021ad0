#pragma once
// Fills FigureData from closed-loop runs of the simulator (merge_sim). Compiled into merge_render
// only when merge_sim exists (MERGE_RENDER_HAS_SIM).
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"
#include "render/figure_data.hpp"

namespace merge::render {

struct SimFigureOptions {
  bool value_map = true;      // re-plan one DMDP step with keep_values for the value-map figure
  /// [s] the simulation time of that plan (nearest planned step). Negative: automatic, the
  /// step from which the DMDP ego, at its speed there, reaches the merge start in half a
  /// horizon (so the zones fill the map), or 0 if it is already past it.
  double value_map_t_s = -1;
};

/// The figure data of runs of one scenario (any planners, in order); the value map is computed
/// by re-running the DMDP plan of the chosen step with PlanOptions::keep_values.
FigureData build_figure_data(const scenario::Scenario& s, const std::vector<sim::Run>& runs,
                             const SimFigureOptions& options = {});

/// Simulates the scenario with the DMDP planner and the IDM baseline and builds the figure data.
/// `runs` (optional) receives the two runs.
FigureData simulate_figure_data(const scenario::Scenario& s, const SimFigureOptions& options = {},
                                std::vector<sim::Run>* runs = nullptr);

}  // namespace merge::render
