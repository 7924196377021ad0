#pragma once
// Which planner drives the ego in a run: the DMDP planner (safe model with constant-speed or
// bounded prediction, or the paper's model), the IDM baseline, or SUMO's own driver. One run
// function for every front end (simulate, compare, batch, safety campaigns): run_planner, which
// also chooses the world from the scenario's traffic block (internal, or SUMO); run_replay runs
// in the traffic of a recorded run instead.
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::study {

struct PlannerConfig {
  sim::PlannerKind kind = sim::PlannerKind::kDmdp;
  scenario::PlannerModel model = scenario::PlannerModel::kSafe;
  scenario::PredictionSettings prediction;  // the safe model's

  /// "dmdp" (safe model, constant speed), "dmdp-bounded", "dmdp-paper", "idm", "sumo".
  std::string label() const;
};

/// Parses "safe" (or "dmdp"), "bounded", "paper", "idm" or "sumo" (SUMO's own driver; needs
/// traffic.engine "sumo") (comma-separated: a list). Throws
/// std::invalid_argument naming the item.
PlannerConfig parse_planner(const std::string& name);
std::vector<PlannerConfig> parse_planner_list(const std::string& list);

/// The scenario with the configuration's model and prediction (IDM: unchanged).
scenario::Scenario configured(scenario::Scenario s, const PlannerConfig& p);

/// One closed-loop run of the scenario with the configuration, in the world of its traffic block:
/// the internal simulator, or SUMO (merge/sumo/sim_world.hpp, in one worker process a calling
/// thread, kept for its later runs; a SUMO failure ends the run with EndReason::kWorldError and
/// SUMO's message). The sumo planner on the internal engine ends at
/// once with kPlannerError, saying so.
sim::Run run_planner(const scenario::Scenario& s, const PlannerConfig& p,
                     const sim::SimOptions& hooks = {});

/// One closed-loop run of the scenario with the configuration in the traffic of a recorded run
/// (merge/sim/replay_world.hpp), whatever the scenario's traffic block says: no SUMO is started.
/// The run ends at the recording's last step at the latest (EndReason::kRecordingEnd). Throws
/// std::invalid_argument when the recording does not fit the scenario; the sumo planner (SUMO's
/// own driver) ends at once with kPlannerError, saying so.
sim::Run run_replay(const scenario::Scenario& s, const PlannerConfig& p, const sim::Run& recorded,
                    const sim::SimOptions& hooks = {});

}  // namespace merge::study
