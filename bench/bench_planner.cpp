// Micro-benchmarks of one plan on the reference grids (docs/performance.md).
//   build/release/bench_planner [--benchmark_format=json]
// Counters: states and state-action pairs per plan, ns per pair.
#include <benchmark/benchmark.h>

#include "merge/dmdp.hpp"

namespace {

using namespace merge::dmdp;

// R1: dt 0.5 s, dj 0.5 m/s^3, j_max 2, a_max 2, v_cap 35, 10 s, 0.5 m cells.
// R0: the same with dj 1 m/s^3 and no thinning (exact).
LatticeParams reference_grid(bool r0, int threads) {
  LatticeParams p;
  p.dt_s = 0.5;
  p.dj_mps3 = r0 ? 1.0 : 0.5;
  p.j_max_mps3 = 2.0;
  p.a_max_mps2 = 2.0;
  p.v_cap_mps = 35.0;
  p.horizon_steps = 20;
  p.gamma = 0.95;
  p.thinning = r0 ? Thinning{1, 0.0} : Thinning{1, 0.5};
  p.threads = threads;
  return p;
}

// The paper's slowest case: no other vehicle and a high speed limit.
Problem empty_road() {
  Problem pr;
  pr.ego = {0.0, 22.0, 0.0};
  pr.speed_limit = SpeedLimit::constant(33.3);
  return pr;
}

// Two vehicles at 80 km/h, 80 m apart around the ego's future gap, ramp limit rising from 60
// to 80 km/h, zones acting from the merge section at 100 m.
Problem two_vehicles(const LatticeParams& p) {
  Problem pr;
  pr.ego = {0.0, 16.5, 0.0};
  pr.speed_limit = SpeedLimit{{{0.0, 16.7}, {100.0, 22.2}}};
  pr.zones_from_m = 100.0;
  pr.obstacles.push_back(predict_constant_speed(60.0, 22.2, {}, p.dt_s, p.horizon_steps));
  pr.obstacles.push_back(predict_constant_speed(-20.0, 22.2, {}, p.dt_s, p.horizon_steps));
  return pr;
}

void run(benchmark::State& state, const Problem& pr, const LatticeParams& p) {
  Planner planner;
  // One plan before timing: the first plan of a Planner allocates and touches its buffers (page
  // faults, some 0.2 s on the machine measured), which a vehicle pays once at start-up, not per
  // plan.
  PlanResult r = planner.plan(pr, p);
  for (auto _ : state) {
    r = planner.plan(pr, p);
    benchmark::DoNotOptimize(r.value);
  }
  if (!r.status.ok()) state.SkipWithError(r.status.message.c_str());
  else if (!r.feasible()) state.SkipWithError(to_string(r.feasibility));
  state.counters["states"] = static_cast<double>(r.stats.states);
  state.counters["pairs"] = static_cast<double>(r.stats.state_action_pairs);
  state.counters["ns_per_pair"] = benchmark::Counter(
      static_cast<double>(r.stats.state_action_pairs),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_R1_EmptyRoad(benchmark::State& s) {
  const auto p = reference_grid(false, static_cast<int>(s.range(0)));
  run(s, empty_road(), p);
}
void BM_R0_EmptyRoad(benchmark::State& s) {
  const auto p = reference_grid(true, static_cast<int>(s.range(0)));
  run(s, empty_road(), p);
}
void BM_R1_TwoVehicles(benchmark::State& s) {
  const auto p = reference_grid(false, static_cast<int>(s.range(0)));
  run(s, two_vehicles(p), p);
}
void BM_R0_TwoVehicles(benchmark::State& s) {
  const auto p = reference_grid(true, static_cast<int>(s.range(0)));
  run(s, two_vehicles(p), p);
}

}  // namespace

BENCHMARK(BM_R1_EmptyRoad)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_R0_EmptyRoad)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_R1_TwoVehicles)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_R0_TwoVehicles)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
