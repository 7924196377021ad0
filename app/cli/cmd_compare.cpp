// merge-studio compare FILE...: both planners on every scenario, a metrics table.
#include <iostream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/summary.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio compare FILE... [--format markdown|csv|json] [--out FILE]\n"
    "                                    [--set key=value ...]\n"
    "\n"
    "Runs the closed loop with the DMDP planner and with the IDM baseline on every scenario\n"
    "and prints one table, the two planners' rows side by side (Markdown by default).\n"
    "Columns: docs/simulation.md, \"Metrics\".\n"
    "\n"
    "  --format F       markdown (default), csv or json\n"
    "  --out FILE       write the table there (atomically) instead of stdout\n"
    "  --set key=value  override a field of every scenario (repeatable)\n"
    "\n"
    "Every file is validated before anything runs. Exit status: 0 every run completed (lane-end\n"
    "violations are results, shown in the table), 1 a planner refused a request, 2 bad input.\n";

int run_compare(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"format", "out", "set"});
  if (p.positional.empty()) throw UsageError("compare wants at least one scenario FILE");
  const std::string format = p.get("format").value_or("markdown");
  if (format != "markdown" && format != "csv" && format != "json")
    throw UsageError("--format must be markdown, csv or json, got '" + format + "'");
  const std::vector<Override> ov = single_overrides(p, "compare");
  std::vector<scenario::Scenario> scenarios;
  for (const auto& f : p.positional) scenarios.push_back(load_with_overrides(f, ov));
  std::vector<SummaryRow> rows;
  bool failed = false;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (const auto kind : {sim::PlannerKind::kDmdp, sim::PlannerKind::kIdm}) {
      std::cerr << "compare: " << scenarios[i].name << " (" << sim::to_string(kind) << ")\n";
      sim::SimOptions opt;
      opt.planner = kind;
      const sim::Run run = sim::simulate(scenarios[i], opt);
      if (run.end == sim::EndReason::kPlannerError) {
        std::cerr << p.positional[i] << ": planner refused a request: " << run.error << "\n";
        failed = true;
      }
      rows.push_back({p.positional[i], scenarios[i].name, sim::to_string(kind), "",
                      sim::compute_metrics(run, scenarios[i])});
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
