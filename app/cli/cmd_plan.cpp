// merge-studio plan FILE: one DMDP plan from the scenario's initial state, as JSON.
#include <iostream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "merge/dmdp.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio plan FILE [--set key=value ...] [--out plan.json]\n"
    "\n"
    "One DMDP plan from the scenario's initial state (every vehicle predicted at constant\n"
    "speed), printed as JSON on stdout (or written atomically to --out):\n"
    "  feasible, feasibility, value (of the initial state), jerk [m/s^3],\n"
    "  trajectory [{t, a, v, l, j}], truncated, status,\n"
    "  stats {states, state_action_pairs, rows, bytes, forward_ms, sweep_ms, extract_ms, time_ms}.\n"
    "\n"
    "  --set key=value  override a scenario field first (dotted path or JSON pointer), e.g.\n"
    "                   --set planner.lattice.dj_mps3=1  (repeatable)\n"
    "  --out FILE       write the JSON there instead of stdout\n"
    "\n"
    "Exit status: 0 feasible plan, 1 no feasible plan, 2 bad input (file, options, or the\n"
    "planner refused the settings, e.g. over its memory budget).\n";

int run_plan(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"set", "out"});
  if (p.positional.size() != 1) throw UsageError("plan wants exactly one scenario FILE");
  const std::vector<Override> ov = single_overrides(p, "plan");
  const scenario::Scenario s = load_with_overrides(p.positional.front(), ov);
  const dmdp::Problem problem = sim::initial_problem(s);
  dmdp::Planner planner;
  const dmdp::PlanResult r = planner.plan(problem, s.planner.lattice);

  nlohmann::json j;
  j["scenario"] = s.name;
  j["status"] = {{"ok", r.status.ok()}, {"code", dmdp::to_string(r.status.code)},
                 {"message", r.status.message}};
  j["feasible"] = r.feasible();
  j["feasibility"] = dmdp::to_string(r.feasibility);
  j["value"] = sim::num(r.value);
  j["jerk"] = r.jerk_mps3;
  j["truncated"] = r.truncated;
  j["trajectory"] = nlohmann::json::array();
  for (const auto& t : r.trajectory)
    j["trajectory"].push_back(
        {{"t", t.t_s}, {"a", t.a_mps2}, {"v", t.v_mps}, {"l", t.l_m}, {"j", t.j_mps3}});
  j["stats"] = {{"states", r.stats.states},
                {"state_action_pairs", r.stats.state_action_pairs},
                {"rows", r.stats.rows},
                {"bytes", r.stats.bytes},
                {"forward_ms", r.stats.forward_ms},
                {"sweep_ms", r.stats.sweep_ms},
                {"extract_ms", r.stats.extract_ms},
                {"time_ms", r.stats.total_ms}};
  if (!r.status.ok()) {
    std::cerr << p.positional.front() << ": planner refused the request: " << r.status.message
              << "\n";
    return kExitBadInput;
  }
  write_output(p.get("out").value_or(""), j.dump(2) + "\n");
  return r.feasible() ? kExitOk : kExitFailed;
}

const Registration reg{{"plan", "One DMDP plan from the initial state, as JSON", kHelp, run_plan}};

}  // namespace
}  // namespace merge::cli
