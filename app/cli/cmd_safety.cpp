// merge-studio safety: a safety and liveness campaign over generated scenarios (docs/safety.md).
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/study/safety_campaign.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio safety [--grid R1|R0|coarse] [--runs N] [--seed S]\n"
    "                           [--traffic constant|within|beyond] [--planners LIST]\n"
    "                           [--jobs J] [--save-failures DIR] [--out FILE.md]\n"
    "\n"
    "Generates N random merge scenarios (seeds S, S+1, ...; docs/safety.md), each with a safe\n"
    "solution shown by a witness motion, runs every planner of LIST on each in closed loop and\n"
    "prints, per planner: runs, unsafe runs (a prohibited zone before the merge, the lane end\n"
    "unmerged, or a collision after it), merges, merge time, the surrogate safety measures (min\n"
    "TTC, RSS margins, DRAC) and the fallbacks used; then how many first plans are infeasible for\n"
    "the paper's problem and for the safe model's.\n"
    "\n"
    "  --grid G          R1 (default, the shipped grid), R0 (exact lattice) or coarse\n"
    "  --runs N          scenarios (default 100)\n"
    "  --seed S          first seed (default 1)\n"
    "  --traffic T       constant (default), within (speed changes within 2 m/s^2) or beyond\n"
    "                    (2.5-5 m/s^2)\n"
    "  --planners LIST   comma-separated from: safe (DMDP, constant-speed prediction), bounded\n"
    "                    (DMDP, bounded-acceleration prediction of 2 m/s^2), paper (the paper's\n"
    "                    closed loop), idm; default safe,paper,idm\n"
    "  --jobs J          scenarios run at once (default 2)\n"
    "  --save-failures D write every scenario with an unsafe run of a DMDP planner of the safe\n"
    "                    model to D/<name>.json (regression files)\n"
    "  --out FILE.md     the table to a file as well\n"
    "\n"
    "Exit status: 0 the safe-model DMDP planners had no unsafe run, 1 some had, 2 bad input.\n";

int positive_int(const ParsedArgs& p, const std::string& name, int fallback) {
  const auto v = p.get(name);
  if (!v) return fallback;
  try {
    const int x = std::stoi(*v);
    if (x > 0) return x;
  } catch (const std::exception&) {
  }
  throw UsageError("--" + name + " must be a positive integer, got '" + *v + "'");
}

bool safe_model(const study::PlannerConfig& p) {
  return p.kind == sim::PlannerKind::kDmdp && p.model == scenario::PlannerModel::kSafe;
}

int run_safety(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"grid", "runs", "seed", "traffic", "planners", "jobs",
                                         "save-failures", "out"});
  study::CampaignOptions o;
  o.grid = p.get("grid").value_or("R1");
  if (o.grid != "R1" && o.grid != "R0" && o.grid != "coarse")
    throw UsageError("--grid must be R1, R0 or coarse, got '" + o.grid + "'");
  o.runs = positive_int(p, "runs", 100);
  o.first_seed = static_cast<std::uint64_t>(positive_int(p, "seed", 1));
  o.jobs = positive_int(p, "jobs", 2);
  const std::string traffic = p.get("traffic").value_or("constant");
  if (traffic == "within") o.generator.traffic = study::TrafficKind::kWithinBounds;
  else if (traffic == "beyond") o.generator.traffic = study::TrafficKind::kBeyondBounds;
  else if (traffic != "constant") throw UsageError("--traffic must be constant, within or beyond");
  o.planners = planner_list(p.get("planners").value_or("safe,paper,idm"));

  int shown = -1;
  const study::CampaignResult r = run_campaign(o, [&shown](int done, int total) {
    if (done * 20 / total == shown) return;  // every 5 %
    shown = done * 20 / total;
    std::cerr << "safety: " << done << "/" << total << " scenarios\n";
  });
  std::ostringstream os;
  os << "Grid " << o.grid << ", " << o.runs << " scenarios (seeds " << o.first_seed << ".."
     << o.first_seed + static_cast<std::uint64_t>(o.runs) - 1 << "), " << traffic
     << " traffic, " << fixed(r.wall_s, 1) << " s\n\n"
     << study::summary_markdown(r) << "\nFirst plans with no safe sequence: paper problem "
     << r.paper_first_plan_infeasible << ", safe model's problem " << r.safe_first_plan_infeasible
     << " (of " << o.runs << ")\n";
  std::cout << os.str();
  if (const auto out = p.get("out")) write_output(*out, os.str());

  bool unsafe = false;
  const auto dir = p.get("save-failures");
  for (const study::ScenarioOutcome& s : r.scenarios)
    for (const study::RunOutcome& run : s.runs) {
      if (!run.metrics.safety.unsafe || !safe_model(o.planners[static_cast<std::size_t>(run.planner)]))
        continue;
      unsafe = true;
      std::cerr << "unsafe: " << s.generated.scenario.name << " ("
                << o.planners[static_cast<std::size_t>(run.planner)].label() << ")\n";
      if (dir) {
        std::filesystem::create_directories(*dir);
        scenario::save_scenario(s.generated.scenario,
                                std::filesystem::path(*dir) / (s.generated.scenario.name + ".json"));
      }
    }
  return unsafe ? kExitFailed : kExitOk;
}

const Registration reg{{"safety", "A safety and liveness campaign over generated scenarios",
                        kHelp, run_safety}};

}  // namespace
}  // namespace merge::cli
