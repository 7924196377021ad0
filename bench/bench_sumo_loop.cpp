// A 40 s closed-loop episode of the DMDP ego (R1, the shipped grid) on scenarios/sumo_merge.json,
// in one run (docs/performance.md, "SUMO as the world"):
//   - SUMO as the world (1200 veh/h, seed 1; one worker process, started untimed and reused);
//   - the internal loop in the traffic of that SUMO episode, replayed (merge/sim/replay_world.hpp;
//     the SUMO run is recorded once, untimed): the same planner among the same vehicles, only the
//     world differs, so SUMO / replayed is what SUMO costs the closed loop;
//   - the internal simulator on the scenario's two listed vehicles only (other traffic);
//   - SUMO's own driver, no planner (the world's own cost).
//   build/release/bench_sumo_loop
// Counters, per episode: plan_ms (PlanStats::total_ms of the new plans, summed), world_ms (the
// time inside the world's start and advance: SUMO's steps and their exchange, or the replay's
// copies) and rest_ms (everything else: the loop, the verification, the measurement path), all
// wall time; cpu_ms (this process's CPU time, every thread, plus the SUMO worker's); the planner's
// states a plan (the same traffic gives about the same work); control steps, vehicles seen.
// BM_Episode40s_SumoThenReplayedInTurn runs a SUMO episode and its replay in turn: the ratio of
// the requirement, measured so that a changing load on the host slows both alike.
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <exception>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/replay_world.hpp"
#include "merge/study/planner_config.hpp"
#include "merge/sumo/sim_world.hpp"

namespace {

using namespace merge;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// A world that times another one.
class TimedWorld final : public sim::World {
 public:
  explicit TimedWorld(sim::World& inner) : inner_(inner) {}
  sim::Observation start() override { return timed([&] { return inner_.start(); }); }
  sim::Observation advance(const sim::EgoMotion& m) override {
    return timed([&] { return inner_.advance(m); });
  }
  const std::vector<scenario::Vehicle>& vehicles() const override { return inner_.vehicles(); }
  bool drives_ego() const override { return inner_.drives_ego(); }
  double ms() const { return ms_; }

 private:
  sim::Observation timed(const std::function<sim::Observation()>& f) {
    const auto t0 = Clock::now();
    sim::Observation o = f();
    ms_ += ms_since(t0);
    return o;
  }
  sim::World& inner_;
  double ms_ = 0;
};

scenario::Scenario episode(scenario::TrafficEngine engine) {
  scenario::Scenario s =
      scenario::load_scenario(std::string(MERGE_SOURCE_DIR) + "/scenarios/sumo_merge.json");
  s.traffic.engine = engine;
  s.sim.duration_s = 40.0;
  s.sim.after_merge_s = 40.0;  // the whole 40 s, merged or not
  return s;
}

/// [ms] CPU time of this process (every thread) and of the worker process `pid` (if >= 0), on
/// CPU since they started: the episode's cost whatever else the host runs.
double cpu_ms(pid_t pid) {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  double ms = 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  if (pid >= 0) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/schedstat");
    double on_cpu_ns = 0;
    if (in >> on_cpu_ns) ms += 1e-6 * on_cpu_ns;
  }
  return ms;
}

/// One episode's measures.
struct Episode {
  double wall_ms = 0, plan_ms = 0, world_ms = 0, cpu_ms = 0, states = 0;
  long plans = 0;
  std::size_t steps = 0, vehicles = 0;
  std::string error;  // the run failed
};

// One episode in the world `make_world` returns (built inside the timing: a SUMO episode's files
// and load are part of its cost); `pid` the worker process whose CPU time counts, or -1.
Episode run_episode(const scenario::Scenario& s, sim::PlannerKind planner,
                    const std::function<std::unique_ptr<sim::World>()>& make_world,
                    const std::function<pid_t()>& pid) {
  sim::SimOptions o;
  o.planner = planner;
  Episode e;
  const double cpu0 = cpu_ms(pid());
  const auto t0 = Clock::now();
  sim::Run run;
  double world_ms = 0;
  try {
    const std::unique_ptr<sim::World> inner = make_world();
    TimedWorld world(*inner);
    run = sim::simulate(s, world, o);
    world_ms = world.ms();
  } catch (const std::exception& ex) {  // SUMO failed (or this build has none)
    e.error = ex.what();
    return e;
  }
  e.wall_ms = ms_since(t0);
  e.cpu_ms = cpu_ms(pid()) - cpu0;
  if (run.failed()) e.error = "the run failed: " + run.error;
  e.steps = run.steps.size();
  e.vehicles = run.vehicles.size();
  for (const sim::StepRecord& r : run.steps) {
    e.plan_ms += r.plan_ms;
    if (r.states > 0) e.states += static_cast<double>(r.states), ++e.plans;
  }
  e.world_ms = world_ms;
  return e;
}

// Per episode, averaged over the iterations: wall time (the benchmark's), planner, world, the
// rest, CPU time (worker included), states a plan.
void set_counters(benchmark::State& state, const std::vector<Episode>& es) {
  double plan = 0, world = 0, rest = 0, cpu = 0, states = 0, plans = 0;
  for (const Episode& e : es) {
    plan += e.plan_ms, world += e.world_ms, rest += e.wall_ms - e.plan_ms - e.world_ms;
    cpu += e.cpu_ms, states += e.states, plans += static_cast<double>(e.plans);
  }
  const auto per_episode = benchmark::Counter::kAvgIterations;
  state.counters["plan_ms"] = benchmark::Counter(plan, per_episode);
  state.counters["world_ms"] = benchmark::Counter(world, per_episode);
  state.counters["rest_ms"] = benchmark::Counter(rest, per_episode);
  state.counters["cpu_ms"] = benchmark::Counter(cpu, per_episode);
  state.counters["kstates_per_plan"] = plans > 0 ? 1e-3 * states / plans : 0.0;
  state.counters["steps"] = es.empty() ? 0.0 : static_cast<double>(es.back().steps);
  state.counters["vehicles_seen"] = es.empty() ? 0.0 : static_cast<double>(es.back().vehicles);
}

void time_episodes(benchmark::State& state, const scenario::Scenario& s, sim::PlannerKind planner,
                   const std::function<std::unique_ptr<sim::World>()>& make_world,
                   const std::function<pid_t()>& pid) {
  std::vector<Episode> es;
  for (auto _ : state) {
    es.push_back(run_episode(s, planner, make_world, pid));
    if (!es.back().error.empty()) state.SkipWithError(es.back().error.c_str());
  }
  set_counters(state, es);
}

sumo::World& worker() {
  static sumo::World w;  // started here (WorldError if it cannot be), reused by every episode
  return w;
}
pid_t worker_pid() {
  try {
    return worker().worker_pid();
  } catch (const std::exception&) {  // the episode reports the failure
    return -1;
  }
}
pid_t no_worker() { return -1; }

std::unique_ptr<sim::World> sumo_world(const scenario::Scenario& s, sumo::EgoDriver driver) {
  return std::make_unique<sumo::SimWorld>(s, driver, &worker());
}

const scenario::Scenario& dmdp_scenario(scenario::TrafficEngine engine) {
  static const scenario::Scenario internal =
      study::configured(episode(scenario::TrafficEngine::kInternal), study::parse_planner("dmdp"));
  static const scenario::Scenario sumo =
      study::configured(episode(scenario::TrafficEngine::kSumo), study::parse_planner("dmdp"));
  return engine == scenario::TrafficEngine::kSumo ? sumo : internal;
}

// The SUMO episode of the DMDP ego, recorded once (untimed) for its replays.
const sim::Run& recorded_sumo_episode() {
  static const sim::Run run = [] {
    const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kSumo);
    try {
      sumo::SimWorld w(s, sumo::EgoDriver::kExternal, &worker());
      return sim::simulate(s, w);
    } catch (const std::exception& e) {
      sim::Run failed;
      failed.end = sim::EndReason::kWorldError;
      failed.error = e.what();
      return failed;
    }
  }();
  return run;
}

void BM_Episode40s_Internal(benchmark::State& state) {
  const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kInternal);
  time_episodes(state, s, sim::PlannerKind::kDmdp, [&] { return sim::internal_world(s); },
                no_worker);
}

void BM_Episode40s_Sumo(benchmark::State& state) {
  const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kSumo);
  (void)recorded_sumo_episode();  // starts the worker, untimed (a batch reuses it too)
  time_episodes(state, s, sim::PlannerKind::kDmdp,
                [&] { return sumo_world(s, sumo::EgoDriver::kExternal); }, worker_pid);
}

// The internal loop in the SUMO episode's traffic, replayed.
void BM_Episode40s_SumoTrafficReplayed(benchmark::State& state) {
  const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kSumo);
  const sim::Run& recorded = recorded_sumo_episode();
  if (recorded.failed()) {
    state.SkipWithError(("the SUMO run failed: " + recorded.error).c_str());
    return;
  }
  time_episodes(state, s, sim::PlannerKind::kDmdp,
                [&] { return sim::replay_world(s, recorded); }, no_worker);
}

// The two above in turn, a SUMO episode then its replay each iteration, so that a host whose
// load changes (a shared machine) slows both alike: sumo_over_replayed is the ratio of their
// summed wall times, cpu_sumo_over_replayed of their CPU times (the worker's included).
void BM_Episode40s_SumoThenReplayedInTurn(benchmark::State& state) {
  const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kSumo);
  const sim::Run& recorded = recorded_sumo_episode();
  if (recorded.failed()) {
    state.SkipWithError(("the SUMO run failed: " + recorded.error).c_str());
    return;
  }
  double sumo_ms = 0, replay_ms = 0, sumo_cpu = 0, replay_cpu = 0;
  for (auto _ : state) {
    const Episode a = run_episode(
        s, sim::PlannerKind::kDmdp, [&] { return sumo_world(s, sumo::EgoDriver::kExternal); },
        worker_pid);
    const Episode b = run_episode(
        s, sim::PlannerKind::kDmdp, [&] { return sim::replay_world(s, recorded); }, no_worker);
    if (!a.error.empty() || !b.error.empty()) state.SkipWithError((a.error + b.error).c_str());
    sumo_ms += a.wall_ms, replay_ms += b.wall_ms, sumo_cpu += a.cpu_ms, replay_cpu += b.cpu_ms;
  }
  const auto per_episode = benchmark::Counter::kAvgIterations;
  state.counters["sumo_ms"] = benchmark::Counter(sumo_ms, per_episode);
  state.counters["replayed_ms"] = benchmark::Counter(replay_ms, per_episode);
  state.counters["sumo_over_replayed"] = replay_ms > 0 ? sumo_ms / replay_ms : 0.0;
  state.counters["cpu_sumo_over_replayed"] = replay_cpu > 0 ? sumo_cpu / replay_cpu : 0.0;
}

// SUMO alone: its own driver drives the ego (no planner), the world's cost of the episode.
void BM_Episode40s_SumoWorldOnly(benchmark::State& state) {
  const scenario::Scenario& s = dmdp_scenario(scenario::TrafficEngine::kSumo);
  time_episodes(state, s, sim::PlannerKind::kWorldDriver,
                [&] { return sumo_world(s, sumo::EgoDriver::kSumo); }, worker_pid);
}

}  // namespace

BENCHMARK(BM_Episode40s_Internal)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_Sumo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_SumoTrafficReplayed)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_SumoThenReplayedInTurn)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Episode40s_SumoWorldOnly)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK_MAIN();
