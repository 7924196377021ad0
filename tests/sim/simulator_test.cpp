// The simulator's exact integration, fallback, merge rule and metrics, and the paper's results
// on the shipped scenario files (coarse grid dj = 1 m/s^3 to keep the suite fast).
#include <gtest/gtest.h>

#include <cmath>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"
#include "same_run.hpp"
#include "shipped_scenario.hpp"

using namespace merge;
using merge::testing::load_shipped_coarse;

TEST(Simulator, IntegrateJerkIsExact) {
  const sim::EgoKinematics s{0.5, 20.0, 100.0};
  const double j = -1.5, T = 0.1;
  const auto n = sim::integrate_jerk(s, j, T);
  EXPECT_DOUBLE_EQ(n.a_mps2, 0.5 + j * T);
  EXPECT_NEAR(n.v_mps, 20.0 + 0.5 * T + 0.5 * j * T * T, 1e-14);
  EXPECT_NEAR(n.l_m, 100.0 + 20.0 * T + 0.25 * T * T + j * T * T * T / 6.0, 1e-12);
  // Ten periods of 0.1 s equal one of 1 s (constant jerk).
  sim::EgoKinematics a = s;
  for (int i = 0; i < 10; ++i) a = sim::integrate_jerk(a, j, 0.1);
  const auto b = sim::integrate_jerk(s, j, 1.0);
  EXPECT_NEAR(a.a_mps2, b.a_mps2, 1e-12);
  EXPECT_NEAR(a.v_mps, b.v_mps, 1e-12);
  EXPECT_NEAR(a.l_m, b.l_m, 1e-11);
}

TEST(Simulator, IntegrateStopsAtZeroSpeed) {
  // v = 1, a = -2: stops at t = 0.5 after 0.25 m, and stays.
  const auto n = sim::integrate_jerk({-2.0, 1.0, 0.0}, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(n.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(n.a_mps2, 0.0);
  EXPECT_NEAR(n.l_m, 0.25, 1e-12);
  // With jerk: v = 1 - 2t + t^2 (a=-2, j=2) touches 0 at t = 1 without going below.
  const auto m = sim::integrate_jerk({-3.0, 1.0, 0.0}, 2.0, 1.0);  // v = 1 - 3t + t^2: root 0.381966
  const double tau = (3.0 - std::sqrt(5.0)) / 2.0;
  EXPECT_DOUBLE_EQ(m.v_mps, 0.0);
  EXPECT_NEAR(m.l_m, tau - 1.5 * tau * tau + tau * tau * tau / 3.0, 1e-12);
}

TEST(Simulator, FallbackBrakesWithinLimits) {
  EXPECT_DOUBLE_EQ(sim::fallback_jerk(0.0, 2.0, 2.0, 0.1), -2.0);
  EXPECT_NEAR(sim::fallback_jerk(-1.9, 2.0, 2.0, 0.1), -1.0, 1e-12);  // reaches -2 exactly
  EXPECT_NEAR(sim::fallback_jerk(-2.0, 2.0, 2.0, 0.1), 0.0, 1e-12);
}

TEST(Simulator, ZoneRelation) {
  const dmdp::ZoneBounds z{-35, -15, 15, 35};
  EXPECT_EQ(sim::zone_relation(z, -40), sim::ZoneRelation::kFree);
  EXPECT_EQ(sim::zone_relation(z, -20), sim::ZoneRelation::kCaution);
  EXPECT_EQ(sim::zone_relation(z, 0), sim::ZoneRelation::kProhibited);
  EXPECT_EQ(sim::zone_relation(z, 15), sim::ZoneRelation::kProhibited);
  EXPECT_EQ(sim::zone_relation(z, 36), sim::ZoneRelation::kFree);
}

TEST(Metrics, HandMadeRun) {
  scenario::Scenario s;
  s.road = {100, 150, 300, 25};
  s.ego.length_m = 5;
  s.vehicles.resize(2);
  s.vehicles[0].id = "front";
  s.vehicles[1].id = "rear";
  sim::Run run;
  auto step = [](double t, double a, double v, double l, double j, double vmax, double ms,
                 std::vector<sim::VehicleSample> vs, bool planned = true) {
    sim::StepRecord r;
    r.t_s = t, r.a_mps2 = a, r.v_mps = v, r.l_m = l, r.j_mps3 = j, r.v_max_mps = vmax;
    r.plan_ms = ms, r.planned = planned, r.vehicles = std::move(vs), r.states = 10;
    return r;
  };
  run.steps.push_back(step(0.0, 0.0, 20, 90, 1.0, 25, 3.0, {{150, 20, 0}, {60, 20, 0}}));
  run.steps.push_back(step(0.1, 0.1, 20, 110, -2.0, 25, 1.0, {{152, 20, 0}, {100, 20, 0}}));
  run.steps.push_back(step(0.2, -0.1, 22, 120, 0.0, 25, 2.0, {{154, 20, 0}, {104, 10, 0}}, false));
  run.steps[1].in_prohibited = true;
  run.merge = {true, false, 2, 0.2, 120};
  run.end = sim::EndReason::kAfterMerge;
  const auto m = sim::compute_metrics(run, s);
  EXPECT_TRUE(m.merged);
  EXPECT_DOUBLE_EQ(m.merge_time_s, 0.2);
  EXPECT_EQ(m.front.id, "front");
  EXPECT_DOUBLE_EQ(m.front.m, 154 - 5 - 120);    // 29
  EXPECT_DOUBLE_EQ(m.front.s, 29.0 / 22.0);
  EXPECT_EQ(m.rear.id, "rear");
  EXPECT_DOUBLE_EQ(m.rear.m, 120 - 5 - 104);     // 11
  EXPECT_DOUBLE_EQ(m.rear.s, 11.0 / 10.0);
  EXPECT_DOUBLE_EQ(m.gap_ratio, 29.0 / 11.0);
  EXPECT_DOUBLE_EQ(m.min_gap_m, 5.0);            // step 1: 110 - 5 - 100
  EXPECT_TRUE(m.entered_prohibited);
  EXPECT_EQ(m.prohibited_steps, 1);
  EXPECT_DOUBLE_EQ(m.first_prohibited_t_s, 0.1);
  EXPECT_DOUBLE_EQ(m.max_abs_accel_mps2, 0.1);
  EXPECT_DOUBLE_EQ(m.max_abs_jerk_mps3, 2.0);    // only executed periods
  EXPECT_DOUBLE_EQ(m.rms_jerk_mps3, std::sqrt((1.0 + 4.0) / 2.0));
  EXPECT_DOUBLE_EQ(m.mean_abs_speed_error_mps, (5.0 + 5.0 + 3.0) / 3.0);
  EXPECT_EQ(m.plan_time.count, 2);
  EXPECT_DOUBLE_EQ(m.plan_time.min_ms, 1.0);
  EXPECT_DOUBLE_EQ(m.plan_time.avg_ms, 2.0);
  EXPECT_DOUBLE_EQ(m.plan_time.max_ms, 3.0);
  EXPECT_DOUBLE_EQ(m.plan_time.p99_ms, 3.0);
  EXPECT_EQ(m.end_reason, "after_merge");
}

TEST(Metrics, TimingPercentile) {
  std::vector<double> v;
  for (int i = 1; i <= 200; ++i) v.push_back(i);
  const auto t = sim::timing_stats(v);
  EXPECT_DOUBLE_EQ(t.p99_ms, 198.0);
  EXPECT_DOUBLE_EQ(t.avg_ms, 100.5);
}

TEST(Simulator, ClosedLoopEgoFollowsItsPlannedJerkExactly) {
  auto s = load_shipped_coarse("empty_road.json");
  s.sim.duration_s = 2.0;
  const auto run = sim::simulate(s);
  ASSERT_GE(run.steps.size(), 2u);
  for (std::size_t i = 0; i + 1 < run.steps.size(); ++i) {
    const auto& r = run.steps[i];
    const auto n = sim::integrate_jerk({r.a_mps2, r.v_mps, r.l_m}, r.j_mps3, 0.1);
    EXPECT_DOUBLE_EQ(run.steps[i + 1].l_m, n.l_m);
    EXPECT_DOUBLE_EQ(run.steps[i + 1].v_mps, n.v_mps);
    EXPECT_TRUE(r.feasible);
  }
}

// The end-of-horizon condition (docs/simulation.md), against hand-computed cases. Coarse grid:
// horizon 8 s, 1 m cells. One vehicle at 100 m, 20 m/s, zone offsets [-15, 15]: at t = 8 s its
// prohibited zone is [245, 275], widened by the settling margin a^3/(6 j^2) + 0.01 = 0.343 m, a
// cell and 0.05 m: [243.61, 276.39]. The continuation is held for T = 20 s.
TEST(Simulator, TerminalSetAsksForASafeContinuation) {
  scenario::Scenario s;
  s.road = {200.0, 350.0, 550.0, 27.78};
  s.ego = {50.0, 20.0, 0.0, 5.0};
  auto& lat = s.planner.lattice;
  lat.dt_s = 1.0;
  lat.dj_mps3 = 1.0;
  lat.horizon_steps = 8;
  lat.thinning = {1, 1.0};
  scenario::Vehicle v;
  v.id = "v";
  v.l_m = 100.0;
  v.v_mps = 20.0;
  v.zones.offsets = {-35.0, -15.0, 15.0, 35.0};
  s.vehicles = {v};
  const auto pred = sim::predict(s, {{100.0, 20.0, 0.0}});
  const auto ts = sim::terminal_set(s, 50.0, pred, false, 20.0);
  auto ok = [&](double u, double l) { return !ts.excludes(l, u); };
  EXPECT_TRUE(ok(20.0, 230.0));   // behind it at its speed
  EXPECT_TRUE(ok(0.0, 230.0));    // ... or slower
  EXPECT_FALSE(ok(21.0, 230.0));  // faster: 230 + 21 t reaches 243.6 + 20 t within 20 s
  EXPECT_TRUE(ok(20.0, 290.0));   // ahead of it at its speed
  EXPECT_TRUE(ok(30.0, 290.0));
  EXPECT_FALSE(ok(19.0, 290.0));  // slower: caught at 290 + 19 t = 276.4 + 20 t, t < 20 s
  EXPECT_TRUE(ok(19.0, 300.0));   // ... but not within 20 s from 300 m
  // Before the section: entering it behind the zone is safe (15 m/s from 190 m: at 200 m after
  // 0.66 s the zone's rear is at 256.9 m and stays ahead), entering into it is not.
  EXPECT_TRUE(ok(15.0, 190.0));
  EXPECT_FALSE(ok(30.0, 150.0));  // enters at 200 m after 1.7 s, behind it, then overtakes it
  // Beside the zone before the section, slower than the vehicle: it pulls away before the ego
  // reaches the section (now at 300 m), so holding 10 m/s is safe; 20 m/s is not, and the ego
  // cannot stop from 20 m/s within 48.5 m.
  s.road = {300.0, 350.0, 550.0, 27.78};
  const auto beside = sim::terminal_set(s, 50.0, pred, false, 20.0);
  EXPECT_FALSE(beside.excludes(250.0, 10.0));
  EXPECT_TRUE(beside.excludes(250.0, 20.0));
  // Near the lane end (550 m) while not merged: from 20 m/s the stop takes at most 132 m, so past
  // 416 m the ego must surely merge: past merge_by (350 m) with the RSS gap to the vehicle (now
  // starting at 300 m: front at 460 m at t = 8 s; behind the ego: rss(20, 20) = 18.8 m).
  s.road = {200.0, 350.0, 550.0, 27.78};
  const auto pred2 = sim::predict(s, {{300.0, 20.0, 0.0}});
  const auto end = sim::terminal_set(s, 250.0, pred2, false, 20.0);
  EXPECT_TRUE(end.excludes(480.0, 20.0));   // 480 - 5 - 460 = 15 m < 18.8 m: may not merge
  EXPECT_FALSE(end.excludes(490.0, 20.0));  // 25 m: it merges
  EXPECT_FALSE(end.excludes(400.0, 20.0));  // can still stop before the lane end
  // Once merged the zones act everywhere and the lane end no longer matters.
  const auto merged = sim::terminal_set(s, 250.0, pred2, true, 20.0);
  EXPECT_FALSE(merged.excludes(480.0, 20.0));
  EXPECT_TRUE(merged.excludes(470.0, 20.0));  // inside the zone
}

// While not merged the planner keeps, from the merge start on, the lower of the ramp's and the
// target lane's limits (the ego may merge anywhere there), and sees the lane end as a wall.
TEST(Simulator, UnmergedProblemKeepsTheLowerLimitInTheSectionAndTheWall) {
  scenario::Scenario s;
  s.road = {200.0, 250.0, 550.0, 20.0};
  s.speed_limit.points = {{0.0, 30.0}, {400.0, 10.0}};  // falls through 20 m/s at 200 m
  const auto p = sim::make_problem(s, {0.0, 20.0, 0.0}, {}, false, 0.0);
  EXPECT_DOUBLE_EQ(p.speed_limit.at(100.0), 25.0);        // the ramp's before the section
  EXPECT_NEAR(p.speed_limit.at(199.98), 20.001, 1e-9);     // ramp: 30 - 20 * 199.98 / 400
  EXPECT_NEAR(p.speed_limit.at(300.0), 15.0, 1e-9);        // the ramp's, below the lane's
  s.speed_limit.points = {{0.0, 30.0}};                    // a ramp faster than the lane
  const auto q = sim::make_problem(s, {0.0, 20.0, 0.0}, {}, false, 0.0);
  EXPECT_DOUBLE_EQ(q.speed_limit.at(150.0), 30.0);
  EXPECT_DOUBLE_EQ(q.speed_limit.at(200.0), 20.0);
  EXPECT_DOUBLE_EQ(q.speed_limit.at(500.0), 20.0);
  ASSERT_EQ(q.obstacles.size(), 1u);                       // the wall
  EXPECT_DOUBLE_EQ(q.obstacles[0].at_step[3].pr_m, 550.0);
  const auto merged = sim::make_problem(s, {0.0, 20.0, 300.0}, {}, true, 0.0);
  EXPECT_TRUE(merged.obstacles.empty());
  EXPECT_DOUBLE_EQ(merged.speed_limit.at(0.0), 20.0);
}

TEST(Simulator, BlockedRampStopsBeforeTheMergeSection) {
  const auto s = load_shipped_coarse("blocked_ramp.json");
  const auto run = sim::simulate(s);
  const auto m = sim::compute_metrics(run, s);
  EXPECT_FALSE(m.merged);
  EXPECT_FALSE(m.entered_prohibited);
  EXPECT_LT(run.steps.back().l_m, s.road.merge_start_m);
  EXPECT_LT(run.steps.back().v_mps, 0.5);
}

TEST(PaperResults, Scenario1BalancedGapsAndIdmCloserToRear) {
  const auto s = load_shipped_coarse("paper_scenario1.json");
  sim::SimOptions o;
  const auto d = sim::compute_metrics(sim::simulate(s, o), s);
  ASSERT_TRUE(d.merged);
  EXPECT_EQ(d.front.id, "v1");
  EXPECT_EQ(d.rear.id, "v2");
  EXPECT_GE(d.gap_ratio, 0.67);
  EXPECT_LE(d.gap_ratio, 1.5);
  EXPECT_FALSE(d.entered_prohibited);
  o.planner = sim::PlannerKind::kIdm;
  const auto i = sim::compute_metrics(sim::simulate(s, o), s);
  ASSERT_TRUE(i.merged);
  EXPECT_EQ(i.front.id, "v1");
  EXPECT_EQ(i.rear.id, "v2");
  EXPECT_LT(i.rear.m, i.front.m);
  std::printf("scenario 1: dmdp front %.1f rear %.1f ratio %.2f | idm front %.1f rear %.1f ratio %.2f\n",
              d.front.m, d.rear.m, d.gap_ratio, i.front.m, i.rear.m, i.gap_ratio);
}

TEST(PaperResults, Scenario2DecelerateThenMergeAtAProperDistance) {
  const auto s = load_shipped_coarse("paper_scenario2.json");
  const auto run = sim::simulate(s);
  const auto d = sim::compute_metrics(run, s);
  ASSERT_TRUE(d.merged);
  EXPECT_FALSE(d.entered_prohibited);
  EXPECT_EQ(d.fallbacks, 0);
  // Accelerates first, then decelerates for a while (at least 1 s below -0.2 m/s^2).
  std::size_t k = 0;
  while (k < run.steps.size() && run.steps[k].a_mps2 < 0.3) ++k;
  ASSERT_LT(k, run.steps.size()) << "never accelerated";
  double decel_time = 0;
  for (std::size_t i = k; i < static_cast<std::size_t>(run.merge.step); ++i)
    if (run.steps[i].a_mps2 < -0.2) decel_time += s.planner.control_period_s;
  EXPECT_GE(decel_time, 1.0);
  // Merges behind the hinderer with the rear gap at least the ideal (caution) distance.
  EXPECT_EQ(d.front.id, "v2");
  ASSERT_FALSE(d.rear.id.empty());
  const auto& rear = s.vehicles[2];
  const double ideal = rear.zones.offsets.cf_m - s.ego.length_m;  // bumper gap at cf
  EXPECT_GE(d.rear.m, ideal);
  sim::SimOptions o;
  o.planner = sim::PlannerKind::kIdm;
  const auto i = sim::compute_metrics(sim::simulate(s, o), s);
  std::printf("scenario 2: dmdp front %.1f rear %.1f prohibited %d | idm front %.1f rear %.1f "
              "prohibited %d (%d steps) min gap %.1f\n",
              d.front.m, d.rear.m, d.entered_prohibited, i.front.m, i.rear.m,
              i.entered_prohibited, i.prohibited_steps, i.min_gap_m);
}

// The simulator's one Planner, reused over a closed loop whose consecutive lattices are alike
// (what a plan leaves in the reused grids and arrays is most likely to be read by the next one
// there), gives at every re-plan what a fresh planner gives on the same problem.
TEST(Simulator, ReusedPlannerEqualsFreshPlannersOverAClosedLoop) {
  for (const char* name : {"paper_scenario2.json", "paper_scenario1.json"}) {
    SCOPED_TRACE(name);
    scenario::Scenario s = load_shipped_coarse(name);
    dmdp::LatticeParams& p = s.planner.lattice;
    p.dt_s = 0.5;
    p.dj_mps3 = 1.0;
    p.thinning = dmdp::Thinning{1, 0.5};
    p.threads = 2;
    int plans = 0, differ = 0;
    sim::SimOptions opt;
    opt.planner = sim::PlannerKind::kDmdp;
    opt.on_plan = [&](const sim::StepRecord& rec, const dmdp::Problem& given, const dmdp::PlanResult& r) {
      if (plans++ % 2 != 0) return;  // every other re-plan keeps the suite fast
      const dmdp::Problem problem = sim::problem_at(s, rec);
      if (problem.obstacles.size() != given.obstacles.size()) ++differ;
      const dmdp::PlanResult fresh = dmdp::plan(problem, p);
      if (fresh.value != r.value || fresh.stats.states != r.stats.states ||
          fresh.stats.state_action_pairs != r.stats.state_action_pairs)
        ++differ;
    };
    sim::simulate(s, opt);
    EXPECT_GT(plans, 50);
    EXPECT_EQ(differ, 0) << "of " << plans / 2 << " re-plans compared";
  }
}

// A planner shared by successive runs (the editor's re-runs) plans exactly what a run's own
// planner does, whatever it planned before: every step's state and decision bit for bit, for
// the safe and the paper models.
TEST(Simulator, ASharedPlannerGivesTheSameRunsAsAFreshOne) {
  dmdp::Planner shared;
  for (const char* model : {"safe", "paper"}) {
    for (const char* name : {"paper_scenario2.json", "paper_scenario1.json"}) {
      scenario::Scenario s = load_shipped_coarse(name);
      s.planner.model = std::string(model) == "safe" ? scenario::PlannerModel::kSafe
                                                     : scenario::PlannerModel::kPaper;
      sim::SimOptions with_shared;
      with_shared.dmdp_planner = &shared;
      const sim::Run a = sim::simulate(s, with_shared), b = sim::simulate(s);
      merge::testing::expect_same_run(a, b, std::string(model) + " " + name);
    }
  }
}

// A plan the caller already made of the first step's problem (the editor's first plan) is taken
// by that step, not planned again, and the run is the one planned throughout, in turn or ahead.
// One of another problem is not taken. A tampered one (the result of a
// problem with no way out) is what the first step records: the known plan is really used.
TEST(Simulator, AKnownPlanOfTheFirstProblemIsTakenAndTheRunIsTheSame) {
  const scenario::Scenario s = load_shipped_coarse("paper_scenario2.json");
  const sim::Run plain = sim::simulate(s);
  dmdp::Planner planner;
  sim::SimOptions::KnownPlan known{sim::initial_problem(s), s.planner.lattice, {}};
  known.result = planner.plan(known.problem, known.params);
  sim::PlanAhead ahead;
  for (bool plan_ahead : {false, true}) {
    sim::SimOptions o;
    o.known_plan = &known;
    o.plan_ahead = plan_ahead ? &ahead : nullptr;
    const sim::Run r = sim::simulate(s, o);
    EXPECT_TRUE(r.took_known_plan) << plan_ahead;
    merge::testing::expect_same_run(plain, r, plan_ahead ? "ahead" : "in turn");
  }
  sim::SimOptions::KnownPlan other = known;
  other.problem.ego.v_mps += 1.0;
  sim::SimOptions o;
  o.known_plan = &other;
  const sim::Run r = sim::simulate(s, o);
  EXPECT_FALSE(r.took_known_plan);
  merge::testing::expect_same_run(plain, r, "another problem");
  // The result of a problem whose ego starts inside a vehicle's prohibited zone: infeasible.
  dmdp::Problem trapped = known.problem;
  trapped.zones_from_m = -1e9;
  trapped.obstacles.push_back(dmdp::predict_constant_speed(known.problem.ego.l_m, known.problem.ego.v_mps,
                                                           {-10, -5, 5, 10}, s.planner.lattice.dt_s,
                                                           s.planner.lattice.horizon_steps));
  sim::SimOptions::KnownPlan tampered = known;
  tampered.result = planner.plan(trapped, known.params);
  ASSERT_TRUE(tampered.result.status.ok());
  ASSERT_FALSE(tampered.result.feasible());
  ASSERT_TRUE(plain.steps.at(0).feasible);
  o.known_plan = &tampered;
  const sim::Run t = sim::simulate(s, o);
  EXPECT_TRUE(t.took_known_plan);
  EXPECT_FALSE(t.steps.at(0).feasible);
}

// When no plan is feasible the fallbacks still keep to the speed limit: paper scenario 2 with
// the ego at 27 m/s, where v2's acceleration (unforeseen at constant speed) leaves no feasible
// plan from 1.8 s on. The backup speed changes once went up to 32 m/s under a 27.78 m/s limit.
TEST(Simulator, FallbacksKeepToTheSpeedLimit) {
  const scenario::Scenario s = scenario::load_scenario(
      std::string(MERGE_SOURCE_DIR) + "/tests/data/sim/paper2_fast_ego_accelerating_hinderer.json");
  sim::SimOptions o;
  o.planner = sim::PlannerKind::kDmdp;
  const sim::Run run = sim::simulate(s, o);
  EXPECT_GT(run.unverified_steps + run.backup_steps, 50);  // the fallbacks are what is tested
  int above = 0;
  double worst = 0;
  for (const sim::StepRecord& st : run.steps) {
    const double limit = st.merged ? s.road.target_lane_speed_limit_mps : s.speed_limit.at(st.l_m);
    if (st.v_mps > limit + 1e-9) ++above;
    worst = std::max(worst, st.v_mps - limit);
  }
  EXPECT_EQ(above, 0) << "up to " << worst << " m/s above the limit";
}
