#pragma once
// The analysis layer: turns closed-loop runs of a scenario into the plain figure data that
// app/render draws (render/figure_data.hpp). It runs the planners (merge_study) and re-plans one
// step for the value map; render itself never simulates.
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/simulator.hpp"
#include "render/figure_data.hpp"

namespace merge::analysis {

struct FigureOptions {
  bool value_map = true;      // re-plan one DMDP step with keep_values for the value-map figure
  /// [s] the simulation time of that plan (nearest planned step). Negative: automatic, the
  /// step from which the DMDP ego, at its speed there, reaches the merge start in half a
  /// horizon (so the zones fill the map), or 0 if it is already past it.
  double value_map_t_s = -1;
};

/// The figure data of runs of one scenario (any planners, in order); the value map is computed
/// by re-running the DMDP plan of the chosen step with PlanOptions::keep_values. `metrics_out`
/// (optional) receives each run's metrics, in order, as the table shows them.
render::FigureData build_figure_data(const scenario::Scenario& s, const std::vector<sim::Run>& runs,
                                     const FigureOptions& options = {},
                                     std::vector<sim::Metrics>* metrics_out = nullptr);

/// Adds the value map of options.value_map_t_s to figure data built without one (the DMDP run
/// of `runs`); false when there is no DMDP run or its plan keeps no values.
bool add_value_map(const scenario::Scenario& s, const std::vector<sim::Run>& runs,
                   const FigureOptions& options, render::FigureData* d);

/// A run's outcome at a glance, as the editor's banner shows it: "merged at 11.1 s, 218 m; gap
/// ahead 30.3 m (1.5 s) to v2, behind 76.0 m (3.4 s) to v3" or "no merge: stood still", then
/// each kind of step that did not execute a verified plan, counted ("; 1 fallback; 2 backup
/// steps"; docs/simulation.md, "Which motion is executed").
std::string outcome_text(const sim::Metrics& m, const sim::Run& run);

/// What a run did that is not unsafe (docs/safety.md) but short of what the model asks: "" when
/// nothing, else "; "-separated: after the merge, steps inside a prohibited zone (too close, no
/// contact), a gap to the leader or from the follower below its RSS distance ("follower within
/// its RSS distance (3.2 m short)"); at any time, a speed above the limit ("above the speed
/// limit by up to 1.2 m/s (4.3 km/h)").
std::string caution_text(const sim::Metrics& m);

/// Why a DMDP run with the constant-speed prediction went wrong, where the scenario tells: the
/// vehicles that change speed ("v2 changes speed, which the constant-speed prediction does not
/// foresee"; SUMO's traffic: "SUMO's vehicles change speed, ..."), when the run was unsafe or
/// had steps no motion verified for; "" otherwise (another planner or prediction, or every
/// vehicle at constant speed: then the prediction is exact).
std::string prediction_note(const scenario::Scenario& s, const sim::Run& run, const sim::Metrics& m);

/// Runs the scenario's planner pair (study::scenario_planner_pair: its DMDP planner, then IDM)
/// and builds the figure data. `runs` (optional) receives the runs.
render::FigureData simulate_figure_data(const scenario::Scenario& s,
                                        const FigureOptions& options = {},
                                        std::vector<sim::Run>* runs = nullptr);

}  // namespace merge::analysis
