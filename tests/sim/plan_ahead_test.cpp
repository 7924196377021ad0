// Planning ahead (merge/sim/plan_ahead.hpp): a run that plans the next steps' problems on a
// second thread is, step for step and bit for bit, the run that plans every step in turn: on the
// shipped scenarios at their own grid, on random scenarios of every traffic kind, in a replayed
// traffic with vehicles that come and go, and in a world that cannot foresee its traffic. Most
// steps take a plan made ahead (the loop's motion mostly goes on with its jerk). The pair's own
// rules: an identical problem is taken, another one planned by the caller, an earlier step's
// dropped; identity is bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "merge/dmdp/planner.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/plan_ahead.hpp"
#include "merge/sim/replay_world.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/scenario_generator.hpp"
#include "same_run.hpp"
#include "shipped_scenario.hpp"

using namespace merge;
using merge::testing::load_shipped;
using merge::testing::load_shipped_coarse;
using merge::testing::expect_same_run;

namespace {

long planned_steps(const sim::Run& r) {
  long n = 0;
  for (const sim::StepRecord& s : r.steps) n += s.planned;
  return n;
}

sim::Run run_ahead(const scenario::Scenario& s, sim::PlanAhead& ahead) {
  sim::SimOptions o;
  o.plan_ahead = &ahead;
  return sim::simulate(s, o);
}

// The internal world without its foresight, as a reactive world (SUMO) is.
class WorldWithoutForesight final : public sim::World {
 public:
  explicit WorldWithoutForesight(const scenario::Scenario& s) : inner_(sim::internal_world(s)) {}
  sim::Observation start() override { return inner_->start(); }
  sim::Observation advance(const sim::EgoMotion& m) override { return inner_->advance(m); }
  const std::vector<scenario::Vehicle>& vehicles() const override { return inner_->vehicles(); }

 private:
  std::unique_ptr<sim::World> inner_;
};

dmdp::Problem small_problem(double v0_mps) {
  dmdp::Problem p;
  p.ego = {0.0, v0_mps, 0.0};
  p.speed_limit = dmdp::SpeedLimit::constant(25.0);
  p.obstacles.push_back(dmdp::predict_constant_speed(60.0, 20.0, {}, 0.5, 12));
  return p;
}

dmdp::LatticeParams small_params() {
  dmdp::LatticeParams p;
  p.dj_mps3 = 1.0;
  p.horizon_steps = 12;
  return p;
}

}  // namespace

// The shipped scenarios, paper scenario 2 at its own grid (R1, 2 threads), the others with the
// coarser jerk step of R0: the same runs, and most steps' problems foreseen (who planned them
// depends on the threads' timing, not what).
TEST(PlanAhead, ShippedScenariosRunAsWithoutIt) {
  sim::PlanAhead ahead;
  EXPECT_FALSE(ahead.warmed_up());  // the first run warms its planner up, outside the counts
  for (const char* name : {"paper_scenario2.json", "paper_scenario1.json", "empty_road.json"}) {
    scenario::Scenario s = load_shipped(name);
    if (std::string(name) != "paper_scenario2.json") s.planner.lattice.dj_mps3 = 1.0;
    const sim::Run plain = sim::simulate(s);
    const sim::PlanAhead::Counts before = ahead.counts();
    const sim::Run fast = run_ahead(s, ahead);
    expect_same_run(plain, fast, name);
    EXPECT_TRUE(ahead.warmed_up());
    EXPECT_TRUE(fast.planned_ahead);
    EXPECT_EQ(fast.plan_threads, 1);
    EXPECT_EQ(plain.plan_threads, 2);
    const sim::PlanAhead::Counts after = ahead.counts();
    EXPECT_GT(after.foreseen - before.foreseen, planned_steps(fast) * 3 / 4) << name;
    EXPECT_LE(after.taken - before.taken, after.foreseen - before.foreseen) << name;
    EXPECT_EQ(after.taken - before.taken + after.planned_here - before.planned_here, planned_steps(fast))
        << name;
  }
}

// Random scenarios of every traffic kind, both predictions (the bounded one plans more problems
// a step), on the coarse grid: the same runs.
TEST(PlanAhead, RandomScenariosRunAsWithoutIt) {
  sim::PlanAhead ahead;
  int compared = 0;
  for (const study::TrafficKind traffic : {study::TrafficKind::kConstant, study::TrafficKind::kWithinBounds,
                                           study::TrafficKind::kBeyondBounds}) {
    study::GeneratorOptions g;
    g.traffic = traffic;
    g.grid = study::reference_grid("coarse", 2);
    g.duration_s = 30.0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      scenario::Scenario s = study::generate_scenario(seed * 7919 + 3, g).scenario;
      if (seed % 2 == 0) s.planner.prediction.kind = scenario::PredictionKind::kBoundedAcceleration;
      const std::string what = std::string(study::to_string(traffic)) + " " + s.name;
      expect_same_run(sim::simulate(s), run_ahead(s, ahead), what);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 12);
  EXPECT_GT(ahead.counts().foreseen, 0);
}

// A replayed traffic whose second vehicle leaves the road for a while: the same run (no plan
// is made ahead across the steps where the planners' view changes).
TEST(PlanAhead, ReplayedTrafficWithGapsRunsAsWithoutIt) {
  scenario::Scenario s = load_shipped_coarse("paper_scenario2.json");
  sim::Run recorded = sim::simulate(s);
  for (std::size_t k = 40; k < 60 && k < recorded.steps.size(); ++k)
    recorded.steps[k].vehicles[1] = sim::absent_sample();
  sim::PlanAhead ahead;
  const std::unique_ptr<sim::World> w1 = sim::replay_world(s, recorded);
  const std::unique_ptr<sim::World> w2 = sim::replay_world(s, recorded);
  sim::SimOptions o;
  const sim::Run plain = sim::simulate(s, *w1, o);
  o.plan_ahead = &ahead;
  const sim::Run fast = sim::simulate(s, *w2, o);
  expect_same_run(plain, fast, "replay");
  EXPECT_GT(ahead.counts().foreseen, 0);
}

// A world that cannot tell its traffic's future plans as without (every plan in turn, on the
// lattice's threads): the same run.
TEST(PlanAhead, AWorldWithoutForesightPlansNothingAhead) {
  scenario::Scenario s = load_shipped_coarse("paper_scenario1.json");
  sim::PlanAhead ahead;
  WorldWithoutForesight w(s);
  sim::SimOptions o;
  o.plan_ahead = &ahead;
  const sim::Run fast = sim::simulate(s, w, o);
  expect_same_run(sim::simulate(s), fast, "no foresight");
  EXPECT_EQ(ahead.counts().foreseen + ahead.counts().planned_here, 0);
  EXPECT_FALSE(fast.planned_ahead);
  EXPECT_EQ(fast.plan_threads, s.planner.lattice.threads);
}

// The pair's rules on single problems.
TEST(PlanAhead, TakesAnIdenticalProblemOnlyPlansAnotherAndDropsEarlierSteps) {
  const dmdp::LatticeParams params = small_params();
  const dmdp::Problem p = small_problem(20.0), q = small_problem(21.0);
  const dmdp::PlanResult fresh = dmdp::plan(p, params);
  ASSERT_TRUE(fresh.feasible());
  dmdp::Planner own;
  sim::PlanAhead ahead;

  ahead.submit(3, p, params);
  ahead.wait();
  const dmdp::PlanResult taken = ahead.plan(3, p, params, own);  // identical: taken
  EXPECT_EQ(ahead.counts().taken, 1);
  EXPECT_EQ(taken.value, fresh.value);
  EXPECT_EQ(taken.jerk_mps3, fresh.jerk_mps3);
  EXPECT_EQ(taken.stats.states, fresh.stats.states);

  ahead.submit(4, p, params);
  const dmdp::PlanResult other = ahead.plan(4, q, params, own);  // not identical: planned here
  EXPECT_EQ(ahead.counts().planned_here, 1);
  EXPECT_EQ(other.value, dmdp::plan(q, params).value);

  const dmdp::PlanResult late = ahead.plan(5, p, params, own);  // p was for step 4: dropped
  EXPECT_EQ(ahead.counts().planned_here, 2);
  EXPECT_EQ(late.value, fresh.value);
  EXPECT_EQ(ahead.counts().taken, 1);

  dmdp::LatticeParams two_threads = params;
  two_threads.threads = 2;  // the thread count does not change a result: still identical
  ahead.submit(6, p, params);
  ahead.wait();
  ahead.plan(6, p, two_threads, own);
  EXPECT_EQ(ahead.counts().taken, 2);
}

// Identity is bit for bit: one ulp of one zone bound, or -0 for +0, is another problem.
TEST(PlanAhead, ProblemsAreIdenticalOnlyBitForBit) {
  const dmdp::Problem p = small_problem(20.0);
  dmdp::Problem q = p;
  EXPECT_TRUE(dmdp::identical(p, q));
  q.obstacles[0].at_step[7].pf_m = std::nextafter(q.obstacles[0].at_step[7].pf_m, 1e9);
  EXPECT_FALSE(dmdp::identical(p, q));
  q = p;
  q.ego.a_mps2 = -0.0;
  EXPECT_FALSE(dmdp::identical(p, q));
  q = p;
  q.obstacles[0].at_step.pop_back();
  EXPECT_FALSE(dmdp::identical(p, q));
  q = p;
  q.terminal.forbidden.push_back({});
  EXPECT_FALSE(dmdp::identical(p, q));

  dmdp::LatticeParams a = small_params(), b = a;
  b.threads = 7;
  EXPECT_TRUE(dmdp::identical(a, b));
  b.gamma = std::nextafter(b.gamma, 1.0);
  EXPECT_FALSE(dmdp::identical(a, b));
}
