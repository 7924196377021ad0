#pragma once
// The planners a scenario is shown with: its own DMDP planner (the file's model and prediction)
// and the IDM baseline, run one after the other. The figures, `merge-studio render` and the GUI
// show this pair; compare, batch and the campaigns choose their planners (planner_config.hpp).
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_config.hpp"

namespace merge::study {

/// The DMDP planner as the scenario file configures it (model, prediction).
PlannerConfig planner_of(const scenario::Scenario& s);

/// planner_of(s), then the IDM baseline.
std::vector<PlannerConfig> scenario_planner_pair(const scenario::Scenario& s);

/// One closed-loop run per configuration, in order; `hooks` go to every run (on_plan is only
/// called by DMDP runs; an exception it throws ends the call).
std::vector<sim::Run> run_planners(const scenario::Scenario& s,
                                   const std::vector<PlannerConfig>& planners,
                                   const sim::SimOptions& hooks = {});

}  // namespace merge::study
