// merge-studio simulate FILE: one closed-loop run.
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_config.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio simulate FILE [--planner dmdp|idm|sumo] [--out run.json|run.csv]\n"
    "                                  [--replay RUN.json] [--plan-ahead] [--set key=value ...]\n"
    "\n"
    "A closed-loop run (docs/simulation.md): the ego re-plans every control period and the\n"
    "other vehicles follow their behaviour, or with traffic.engine=sumo SUMO's reactive traffic\n"
    "(docs/sumo.md). Prints the run's metrics as JSON on stdout.\n"
    "\n"
    "  --planner P      dmdp (default), idm (the Intelligent Driver Model baseline), or sumo\n"
    "                   (SUMO's own driver drives the ego; needs traffic.engine=sumo); also\n"
    "                   bounded, paper (the DMDP planner's other models)\n"
    "  --out FILE       also write the whole run, one record a step: .json (metrics, merge event\n"
    "                   and steps) or .csv (one row a step); written atomically\n"
    "  --replay RUN     run in the traffic of RUN, a run file of this scenario (--out\n"
    "                   run.json): its vehicles move exactly as recorded, without SUMO, and do\n"
    "                   not react to the ego; the run ends by the recording's end\n"
    "  --plan-ahead     plan the next steps' problems ahead on a second thread (the same run,\n"
    "                   sooner on two cores; each plan on one thread; docs/simulation.md)\n"
    "  --set key=value  override a scenario field first (repeatable)\n"
    "\n"
    "Exit status: 0 the run completed, 1 the run failed (the ego reached the lane end unmerged,\n"
    "collided, the planner refused a request or SUMO failed), 2 bad input.\n";

// The run in the scenario's world, or in the traffic of the run file `replay`.
sim::Run run_in_world(const scenario::Scenario& file, const study::PlannerConfig& planner,
                      const std::optional<std::string>& replay, const sim::SimOptions& options) {
  if (!replay) return study::run_planner(file, planner, options);
  if (planner.kind == sim::PlannerKind::kWorldDriver)
    throw UsageError("--replay runs without SUMO: --planner sumo (SUMO's own driver) needs SUMO");
  const sim::Run recorded =
      sim::recorded_traffic_from_json(scenario::load_scenario_json(*replay), file, *replay);
  try {
    return study::run_replay(file, planner, recorded, options);
  } catch (const std::invalid_argument& e) {  // the recording does not fit the scenario
    throw scenario::ScenarioError(*replay, "", e.what());
  }
}

int run_simulate(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"planner", "out", "replay", "set"}, {"plan-ahead"});
  if (p.positional.size() != 1) throw UsageError("simulate wants exactly one scenario FILE");
  study::PlannerConfig planner;
  if (auto pl = p.get("planner")) {
    if (pl->find(',') != std::string::npos) throw UsageError("--planner takes one planner: " + *pl);
    planner = planner_list(*pl).front();
  }
  const std::string out = p.get("out").value_or("");
  const bool csv = out.size() >= 4 && out.compare(out.size() - 4, 4, ".csv") == 0;
  const bool json = out.size() >= 5 && out.compare(out.size() - 5, 5, ".json") == 0;
  if (!out.empty() && !csv && !json) throw UsageError("--out must end in .json or .csv: " + out);
  const std::vector<Override> ov = single_overrides(p, "simulate");
  const scenario::Scenario file = load_with_overrides(p.positional.front(), ov);
  if (planner.label() == "dmdp") {  // the DMDP planner as the file sets it
    planner.model = file.planner.model;
    planner.prediction = file.planner.prediction;
  }
  const scenario::Scenario s = study::configured(file, planner);
  std::optional<sim::PlanAhead> ahead;  // (its thread only when asked for)
  sim::SimOptions options;
  if (p.get("plan-ahead").has_value()) options.plan_ahead = &ahead.emplace();
  const sim::Run run = run_in_world(file, planner, p.get("replay"), options);
  const sim::Metrics m = sim::compute_metrics(run, s);
  if (!out.empty())
    write_output(out, csv ? sim::run_to_csv(run, s) : sim::run_to_json(run, s, m).dump(1) + "\n");
  nlohmann::json j = sim::metrics_to_json(m);
  j["scenario"] = s.name;
  j["planner"] = planner.label();
  std::cout << j.dump(2) << "\n";
  if (run.end == sim::EndReason::kPlannerError)
    std::cerr << p.positional.front() << ": planner refused a request: " << run.error << "\n";
  if (run.end == sim::EndReason::kWorldError)
    std::cerr << p.positional.front() << ": " << run.error << "\n";
  if (run.end == sim::EndReason::kLaneEnd)
    std::cerr << p.positional.front() << ": the ego reached the lane end unmerged\n";
  return run.failed() ? kExitFailed : kExitOk;
}

const Registration reg{{"simulate", "A closed-loop run with the DMDP, IDM or SUMO's driver", kHelp,
                        run_simulate}};

}  // namespace
}  // namespace merge::cli
