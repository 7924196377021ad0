// The safety property (docs/hardening.md): over >= 1000 random feasible scenarios with
// constant-speed traffic (the planner's prediction is exact), the DMDP ego never enters a
// prohibited zone of the real vehicles. With accelerating and braking traffic the prediction is
// wrong; the test counts the runs with violations (the figure in docs/hardening.md).
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "hardening_util.hpp"
#include "merge/dmdp.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"

using namespace hardening;
using merge::scenario::Scenario;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

/// A random scenario: 0..6 target-lane vehicles (constant speed unless `scripted`), an ego
/// before the merge section, the coarse grid. Not yet checked for feasibility.
Scenario random_scenario(std::mt19937& rng, bool scripted) {
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Scenario s = coarse_scenario();
  s.name = "random";
  const double start = uni(120.0, 250.0);
  s.road = {start, start + uni(0.0, 80.0), start + uni(150.0, 400.0), uni(22.0, 30.0)};
  s.speed_limit = merge::dmdp::SpeedLimit::constant(uni(20.0, 30.0));
  s.ego = {uni(0.0, 60.0), uni(12.0, std::min(26.0, s.speed_limit.at(0.0))), 0.0, 5.0};
  s.sim = {40.0, 1.0, 5.0};
  const int n = std::uniform_int_distribution<int>(0, 6)(rng);
  double l = uni(-150.0, 0.0);
  for (int i = 0; i < n; ++i) {
    merge::scenario::Vehicle v;
    v.id = numbered("v", i);
    v.l_m = l;
    v.v_mps = uni(14.0, 28.0);
    if (scripted && uni(0.0, 1.0) < 0.6) {
      v.behaviour.kind = merge::scenario::BehaviourKind::kScripted;
      double t = uni(0.0, 4.0);
      for (int k = 0; k < 2; ++k) {
        v.behaviour.changes.push_back({t, uni(8.0, 32.0), uni(0.5, 3.0)});
        t += uni(2.0, 8.0);
      }
    }
    s.vehicles.push_back(v);
    l += uni(25.0, 140.0);
  }
  return s;
}

/// The initial plan is feasible (the planner has a safe sequence from the start).
bool initially_feasible(const Scenario& s, merge::dmdp::Planner& planner) {
  const auto r = planner.plan(merge::sim::make_problem(s, {s.ego.a_mps2, s.ego.v_mps, s.ego.l_m},
                                                       merge::sim::initial_samples(s), false),
                              s.planner.lattice);
  return r.status.ok() && r.feasible();
}

struct Tally {
  int runs = 0, rejected = 0, violating = 0, lane_end = 0, with_fallbacks = 0, fallbacks = 0,
      merged = 0, braking = 0, kept = 0;
  std::string first_violation;  // the scenario JSON of the smallest violating run
};

Tally measure(int runs, bool scripted, unsigned seed,
              const std::function<void(Scenario&)>& configure = {}) {
  std::mt19937 rng(seed);
  merge::dmdp::Planner planner;
  Tally t;
  std::size_t smallest = SIZE_MAX;
  while (t.runs < runs) {
    Scenario s = random_scenario(rng, scripted);
    if (configure) configure(s);
    try {
      merge::scenario::validate_scenario(s);
    } catch (const merge::scenario::ScenarioError&) {
      ++t.rejected;
      continue;
    }
    if (!initially_feasible(s, planner)) {
      ++t.rejected;
      continue;
    }
    ++t.runs;
    const auto run = merge::sim::simulate(s, {});
    const auto m = merge::sim::compute_metrics(run, s);
    t.merged += m.merged;
    t.lane_end += m.lane_end_violation;
    t.fallbacks += m.fallbacks;
    t.with_fallbacks += m.fallbacks > 0;
    t.braking += run.braking_fallbacks;
    t.kept += run.kept_plans;
    if (m.entered_prohibited) {
      ++t.violating;
      const std::string text = merge::scenario::scenario_to_json(s).dump();
      if (s.vehicles.size() < smallest) {
        smallest = s.vehicles.size();
        t.first_violation = text;
      }
    }
  }
  return t;
}

void print(const char* what, const Tally& t) {
  std::printf("[ safety ] %s: %d runs (%d candidates rejected as invalid or initially infeasible), "
              "%d merged, %d entered a prohibited zone, %d lane-end violations, %d runs with "
              "fallbacks (%d fallback steps, %d of them braking; %d feasible plans set aside for "
              "the committed one)\n",
              what, t.runs, t.rejected, t.merged, t.violating, t.lane_end, t.with_fallbacks,
              t.fallbacks, t.braking, t.kept);
  if (!t.first_violation.empty())
    std::printf("[ safety ] smallest violating scenario: %s\n", t.first_violation.c_str());
}

// Under the sanitizers (10x slower) the same property is checked on fewer runs; the full count
// runs in the Release suite.
int runs_for(int full) { return kSanitized ? full / 10 : full; }

}  // namespace

// The property as the issue states it, on the brief's coarse grid (dt 1 s, dj 1 m/s^3, 8 s
// horizon, 0.1 s re-planning). What makes it hold (docs/simulation.md, "Committed plan and safe
// continuation"): the planner's zones cover the motion between lattice times and the entry into
// the section, its end states must admit a safe continuation (terminal bands), and the simulator
// executes a new plan only when it verifies (plan + continuation clear of the predicted zones at
// every control step to the end of the run), else it keeps the committed plan.
TEST(Safety, ConstantSpeedTrafficNeverEntersAProhibitedZone) {
  const Tally t = measure(runs_for(1000), false, 7);
  print("constant-speed traffic, 8 s horizon, 0.1 s re-plan", t);
  EXPECT_EQ(t.runs, runs_for(1000));
  EXPECT_EQ(t.violating, 0);
  EXPECT_EQ(t.lane_end, 0);
}

// The same property on the two variants that isolated the causes before it held: re-planning
// only at lattice points (control period = dt) and a longer horizon (12 s).
TEST(Safety, ConstantSpeedVariantsNeverEnterAProhibitedZone) {
  const auto t0 = std::chrono::steady_clock::now();
  const Tally lattice_times = measure(runs_for(1000), false, 7, [](Scenario& s) {
    s.planner.control_period_s = s.planner.lattice.dt_s;
  });
  print("constant-speed traffic, 8 s horizon, re-plan every dt = 1 s", lattice_times);
  const Tally longer = measure(runs_for(1000), false, 7, [](Scenario& s) {
    s.planner.lattice.horizon_steps = 12;
  });
  print("constant-speed traffic, 12 s horizon, 0.1 s re-plan", longer);
  std::printf("[ safety ] %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  EXPECT_EQ(lattice_times.violating + lattice_times.lane_end, 0);
  EXPECT_EQ(longer.violating + longer.lane_end, 0);
}

// The smallest reproducer of docs/hardening.md (one faster vehicle from behind; it used to enter
// its zone from t = 11.3 s with 54 fallbacks): clean now, and never by braking.
TEST(Safety, FasterVehicleFromBehindReproducerIsClean) {
  Scenario s = coarse_scenario();
  s.name = "repro";
  s.road = {225.66784110653617, 259.88422758631316, 525.6314498133472, 27.825290308776868};
  s.speed_limit = merge::dmdp::SpeedLimit::constant(28.212276080254405);
  s.ego = {45.63090732914089, 12.100005876083769, 0.0, 5.0};
  merge::scenario::Vehicle v;
  v.id = "v0";
  v.l_m = -91.19976658536156;
  v.v_mps = 27.154298674893546;
  s.vehicles = {v};
  s.sim = {40.0, 1.0, 5.0};
  merge::scenario::validate_scenario(s);
  const auto run = merge::sim::simulate(s, {});
  const auto m = merge::sim::compute_metrics(run, s);
  EXPECT_TRUE(m.merged);
  EXPECT_FALSE(m.entered_prohibited);
  EXPECT_EQ(run.braking_fallbacks, 0);
}

TEST(Safety, AcceleratingAndBrakingTrafficIsCounted) {
  const Tally t = measure(runs_for(300), true, 11);
  print("accelerating and braking traffic", t);
  EXPECT_EQ(t.runs, runs_for(300));
}
