// A 40 s closed-loop episode of the DMDP ego (R1, the shipped grid) on scenarios/sumo_merge.json:
// SUMO as the world (1200 veh/h, seed 1) against the internal simulator on the same scenario
// (its two listed vehicles only), in one run (docs/performance.md, "SUMO as the world").
//   build/release/bench_sumo_loop [--benchmark_repetitions=3]
// Counters, per episode: the planner's time (PlanStats::total_ms of the new plans, summed) and
// the rest (the world, the loop, the verification), control steps, vehicles seen. BM_Episode40s_SumoWorldOnly: SUMO's own driver, no planner (the
// world's own cost).
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/study/planner_config.hpp"

namespace {

using namespace merge;

scenario::Scenario episode(scenario::TrafficEngine engine) {
  scenario::Scenario s =
      scenario::load_scenario(std::string(MERGE_SOURCE_DIR) + "/scenarios/sumo_merge.json");
  s.traffic.engine = engine;
  s.sim.duration_s = 40.0;
  s.sim.after_merge_s = 40.0;  // the whole 40 s, merged or not
  return s;
}

void run_episodes(benchmark::State& state, scenario::TrafficEngine engine,
                  const char* planner = "dmdp") {
  const scenario::Scenario s = episode(engine);
  const study::PlannerConfig dmdp = study::parse_planner(planner);
  double steps = 0, plan_ms = 0, rest_ms = 0, vehicles = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const sim::Run run = study::run_planner(s, dmdp);
    const double run_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (run.failed()) state.SkipWithError(("the run failed: " + run.error).c_str());
    steps = static_cast<double>(run.steps.size());
    vehicles = static_cast<double>(run.vehicles.size());
    double ms = 0;
    for (const sim::StepRecord& r : run.steps) ms += r.plan_ms;
    plan_ms += ms;
    rest_ms += run_ms - ms;
  }
  // Per episode, averaged over the iterations: the planner's time and everything else.
  state.counters["plan_ms"] = benchmark::Counter(plan_ms, benchmark::Counter::kAvgIterations);
  state.counters["rest_ms"] = benchmark::Counter(rest_ms, benchmark::Counter::kAvgIterations);
  state.counters["steps"] = steps;
  state.counters["vehicles_seen"] = vehicles;
}

void BM_Episode40s_Internal(benchmark::State& state) {
  run_episodes(state, scenario::TrafficEngine::kInternal);
}
void BM_Episode40s_Sumo(benchmark::State& state) {
  run_episodes(state, scenario::TrafficEngine::kSumo);
}

// SUMO alone: its own driver drives the ego (no planner), the world's cost of the episode.
void BM_Episode40s_SumoWorldOnly(benchmark::State& state) {
  run_episodes(state, scenario::TrafficEngine::kSumo, "sumo");
}

}  // namespace

BENCHMARK(BM_Episode40s_Internal)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_Sumo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_SumoWorldOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
