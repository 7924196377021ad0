// A closed-loop run of a shipped scenario with both planners, and its metrics: the DMDP planner
// re-plans every control period from the ego's measured state; the IDM baseline follows the
// vehicle ahead. Usage: example_02_closed_loop SCENARIO.json
#include <cstdio>
#include <exception>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/simulator.hpp"

namespace {

void print_run(const char* planner, const merge::sim::Metrics& m) {
  if (!m.merged) {
    std::printf("%-5s did not merge (%s)\n", planner, m.end_reason.c_str());
    return;
  }
  std::printf("%-5s merged at t = %.1f s, l = %.1f m; front gap %.1f m, rear gap %.1f m; "
              "entered a prohibited zone: %s; plan %.2f ms on average\n",
              planner, m.merge_time_s, m.merge_position_m, m.front.m, m.rear.m,
              m.entered_prohibited ? "yes" : "no", m.plan_time.avg_ms);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace merge;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.json\n", argv[0]);
    return 2;
  }
  scenario::Scenario s;
  try {
    s = scenario::load_scenario(argv[1]);  // validates every field
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  std::printf("%s: %s\n", s.name.c_str(), s.description.c_str());
  for (const sim::PlannerKind kind : {sim::PlannerKind::kDmdp, sim::PlannerKind::kIdm}) {
    sim::SimOptions options;
    options.planner = kind;
    const sim::Run run = sim::simulate(s, options);
    if (run.failed()) {
      std::fprintf(stderr, "%s: %s %s\n", to_string(kind), to_string(run.end), run.error.c_str());
      return 1;
    }
    print_run(to_string(kind), sim::compute_metrics(run, s));
  }
  return 0;
}
