// merge-studio compare FILE...: the planners on every scenario, a metrics table.
#include <iostream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/summary.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio compare FILE... [--planners LIST] [--format markdown|csv|json]\n"
    "                                    [--out FILE] [--set key=value ...]\n"
    "\n"
    "Runs the closed loop with each planner of LIST on every scenario and prints one table,\n"
    "the planners' rows side by side (Markdown by default). Columns: docs/simulation.md,\n"
    "\"Metrics\".\n"
    "\n"
    "  --planners LIST  comma-separated from: safe (the DMDP planner as the file sets it; the\n"
    "                   safe model by default), bounded (the safe model with bounded-acceleration\n"
    "                   prediction), paper (the paper's closed loop, to see what the safety\n"
    "                   additions change), idm, sumo (SUMO's own driver: with\n"
    "                   traffic.engine=sumo, docs/sumo.md); default safe,idm\n"
    "  --format F       markdown (default), csv or json\n"
    "  --out FILE       write the table there (atomically) instead of stdout\n"
    "  --set key=value  override a field of every scenario (repeatable)\n"
    "\n"
    "Every file is validated before anything runs. Exit status: 0 every run completed (lane-end\n"
    "violations are results, shown in the table), 1 a planner refused a request or SUMO failed,\n"
    "2 bad input.\n";

int run_compare(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"format", "out", "set", "planners"});
  if (p.positional.empty()) throw UsageError("compare wants at least one scenario FILE");
  const std::string format = p.get("format").value_or("markdown");
  const std::vector<study::PlannerConfig> planners = planner_list(p.get("planners").value_or("safe,idm"));
  if (format != "markdown" && format != "csv" && format != "json")
    throw UsageError("--format must be markdown, csv or json, got '" + format + "'");
  const std::vector<Override> ov = single_overrides(p, "compare");
  std::vector<scenario::Scenario> scenarios;
  for (const auto& f : p.positional) scenarios.push_back(load_with_overrides(f, ov));
  std::vector<SummaryRow> rows;
  bool failed = false;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (study::PlannerConfig pc : planners) {
      // "safe" runs the DMDP planner as the file sets it (its model and prediction).
      if (pc.kind == sim::PlannerKind::kDmdp && pc.model == scenario::PlannerModel::kSafe &&
          pc.prediction.kind == scenario::PredictionKind::kConstantSpeed) {
        pc.model = scenarios[i].planner.model;
        pc.prediction = scenarios[i].planner.prediction;
      }
      std::cerr << "compare: " << scenarios[i].name << " (" << pc.label() << ")\n";
      const sim::Run run = study::run_planner(scenarios[i], pc);
      if (run.end == sim::EndReason::kPlannerError || run.end == sim::EndReason::kWorldError) {
        const bool refused = run.end == sim::EndReason::kPlannerError;
        std::cerr << p.positional[i] << ": " << (refused ? "planner refused a request: " : "")
                  << run.error << "\n";
        failed = true;
      }
      rows.push_back({p.positional[i], scenarios[i].name, pc.label(), "",
                      sim::compute_metrics(run, study::configured(scenarios[i], pc))});
    }
  }
  const std::string text = format == "markdown" ? markdown_table(rows)
                           : format == "csv"    ? csv_table(rows)
                                                : json_table(rows);
  write_output(p.get("out").value_or(""), text);
  return failed ? kExitFailed : kExitOk;
}

const Registration reg{{"compare", "Both planners on scenarios, a metrics table side by side",
                        kHelp, run_compare}};

}  // namespace
}  // namespace merge::cli
