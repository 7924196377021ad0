// Infeasible and degenerate situations: the planner says infeasible and why, the simulator's
// fallback (firmest braking the jerk and acceleration limits allow) is applied and recorded, a
// grid over the memory budget is refused before allocation, extreme but valid scenarios run, and
// no NaN reaches a plan, a run or a file.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>

#include "hardening_util.hpp"
#include "merge/dmdp.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/run_io.hpp"

namespace fs = std::filesystem;
using namespace hardening;
using merge::scenario::Scenario;
using merge::scenario::Vehicle;

namespace {

Vehicle vehicle(const std::string& id, double l, double v) {
  Vehicle x;
  x.id = id;
  x.l_m = l;
  x.v_mps = v;
  return x;
}

/// Simulates and checks what every run must satisfy: finite records, finite plans, speed never
/// negative, files without non-finite numbers.
merge::sim::Run checked_run(const Scenario& s, merge::sim::PlannerKind kind) {
  merge::sim::SimOptions opt;
  opt.planner = kind;
  bool plans_finite = true;
  opt.on_plan = [&](const merge::sim::StepRecord&, const merge::dmdp::Problem&,
                    const merge::dmdp::PlanResult& r) {
    plans_finite = plans_finite && std::isfinite(r.value);
    for (double j : r.jerk_mps3) plans_finite = plans_finite && std::isfinite(j);
    for (const auto& t : r.trajectory)
      plans_finite = plans_finite && std::isfinite(t.a_mps2) && std::isfinite(t.v_mps) &&
                     std::isfinite(t.l_m) && std::isfinite(t.j_mps3);
  };
  const merge::sim::Run run = merge::sim::simulate(s, opt);
  EXPECT_TRUE(plans_finite) << s.name << ": a plan holds a non-finite number";
  std::string where;
  EXPECT_TRUE(run_is_finite(run, &where)) << s.name << ": " << where;
  for (const auto& r : run.steps) EXPECT_GE(r.v_mps, 0.0);
  const merge::sim::Metrics m = merge::sim::compute_metrics(run, s);
  const std::string json = merge::sim::run_to_json(run, s, m).dump(1);
  const std::string csv = merge::sim::run_to_csv(run, s);
  EXPECT_FALSE(text_has_non_finite(json)) << s.name;
  EXPECT_FALSE(text_has_non_finite(csv)) << s.name;
  return run;
}

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

TEST(Infeasible, InitialStateProhibitedSaysWhyAndFallsBack) {
  Scenario s = coarse_scenario();
  s.name = "start_prohibited";
  s.ego = {300.0, 25.0, 0.5, 5.0};  // l, v, a: inside the merge section
  s.vehicles = {vehicle("v1", 310.0, 20.0)};  // ego in [295, 325]: prohibited, bodies apart
  s.sim.duration_s = 6.0;
  merge::scenario::validate_scenario(s);

  const auto problem = merge::sim::initial_problem(s);
  const auto plan = merge::dmdp::plan(problem, s.planner.lattice);
  ASSERT_TRUE(plan.status.ok()) << plan.status.message;
  EXPECT_FALSE(plan.feasible());
  EXPECT_EQ(plan.feasibility, merge::dmdp::Feasibility::kInitialStateProhibited);
  EXPECT_STREQ(merge::dmdp::to_string(plan.feasibility), "initial_state_prohibited");
  EXPECT_EQ(plan.value, 0.0);

  const double jmax = s.planner.lattice.j_max_mps3, amax = s.planner.lattice.a_max_mps2;
  {
    // The safe model: nothing can be verified from inside a zone, so the ego takes the graded
    // fallback: the motion that leaves the zone soonest (within its jerk and acceleration
    // limits), and never the blind firmest braking.
    const auto run = checked_run(s, merge::sim::PlannerKind::kDmdp);
    ASSERT_GT(run.fallbacks, 0);
    EXPECT_EQ(run.first_fallback_t_s, 0.0);
    EXPECT_FALSE(run.steps.front().feasible);
    EXPECT_EQ(run.steps.front().decision, merge::sim::Decision::kUnverified);
    EXPECT_EQ(run.braking_steps, 0);
    for (const auto& r : run.steps) {
      EXPECT_LE(std::abs(r.j_mps3), jmax + 1e-9);
      EXPECT_LE(std::abs(r.a_mps2), amax + 1e-9);
    }
    // The ego at 25 m/s, 10 m behind a vehicle at 20 m/s: leaving the zone [295, 325] means
    // falling back behind 295 + 20 t, which the graded choice does instead of staying in it.
    const auto m = merge::sim::compute_metrics(run, s);
    EXPECT_LT(m.prohibited_steps, static_cast<int>(run.steps.size()));
    EXPECT_EQ(m.fallbacks, run.fallbacks);
  }
  {
    // The paper model: no feasible plan means the firmest braking, -j_max until a = -a_max (the
    // last period's jerk lands on it exactly), then hold.
    s.planner.model = merge::scenario::PlannerModel::kPaper;
    const auto run = checked_run(s, merge::sim::PlannerKind::kDmdp);
    EXPECT_EQ(run.steps.front().decision, merge::sim::Decision::kBraking);
    EXPECT_GT(run.braking_steps, 0);
    const double T = s.planner.control_period_s;
    for (const auto& r : run.steps) {
      if (!r.planned || r.decision != merge::sim::Decision::kBraking) continue;
      EXPECT_FALSE(r.feasible);
      EXPECT_DOUBLE_EQ(r.j_mps3, merge::sim::fallback_jerk(r.a_mps2, jmax, amax, T));
      EXPECT_GE(r.a_mps2, -amax - 1e-9);
    }
    EXPECT_DOUBLE_EQ(run.steps.front().j_mps3, -jmax);
  }
}

TEST(Infeasible, NoSafeSequenceBrakesToAStopWithoutNaN) {
  // A wall of standing vehicles over the whole section and an ego too fast to stop before it.
  Scenario s = coarse_scenario();
  s.name = "wall";
  s.speed_limit = merge::dmdp::SpeedLimit::constant(33.0);
  s.ego = {150.0, 30.0, 0.0, 5.0};
  for (int i = 0; i < 10; ++i)
    s.vehicles.push_back(vehicle(numbered("w", i), 220.0 + 40.0 * i, 0.0));
  s.sim.duration_s = 30.0;
  merge::scenario::validate_scenario(s);
  const auto plan = merge::dmdp::plan(merge::sim::initial_problem(s), s.planner.lattice);
  ASSERT_TRUE(plan.status.ok());
  EXPECT_EQ(plan.feasibility, merge::dmdp::Feasibility::kNoSafeSequence);

  for (auto kind : {merge::sim::PlannerKind::kDmdp, merge::sim::PlannerKind::kIdm}) {
    const auto run = checked_run(s, kind);
    if (kind == merge::sim::PlannerKind::kDmdp) {
      EXPECT_GT(run.fallbacks, 0);
      EXPECT_EQ(run.first_fallback_t_s, 0.0);
    }
    EXPECT_FALSE(run.failed()) << merge::sim::to_string(run.end);
  }
}

TEST(Infeasible, OverTheMemoryBudgetIsRefusedBeforeAllocating) {
  Scenario s = coarse_scenario();
  auto& p = s.planner.lattice;
  p.dt_s = 0.1;
  p.dj_mps3 = 0.1;
  p.horizon_steps = 600;  // a minute of 0.1 s steps on the exact lattice: terabytes
  p.thinning = {1, 0.0};
  p.memory_budget_bytes = std::size_t{64} << 20;
  merge::scenario::validate_scenario(s);
  const auto problem = merge::sim::initial_problem(s);

  const long rss0 = max_rss_kib();
  const auto t0 = std::chrono::steady_clock::now();
  merge::dmdp::Planner planner;
  const auto est = planner.estimate(problem, p);
  EXPECT_EQ(est.status.code, merge::dmdp::ErrorCode::kOverMemoryBudget) << est.status.message;
  EXPECT_GT(est.bytes, est.budget_bytes);
  EXPECT_EQ(est.budget_bytes, p.memory_budget_bytes);
  const auto r = planner.plan(problem, p);
  EXPECT_EQ(r.status.code, merge::dmdp::ErrorCode::kOverMemoryBudget);
  EXPECT_EQ(r.feasibility, merge::dmdp::Feasibility::kNotRun);
  EXPECT_TRUE(r.jerk_mps3.empty());
  // The message states the estimate and the limit.
  std::printf("[ budget ] %s\n", r.status.message.c_str());
  EXPECT_NE(r.status.message.find("64"), std::string::npos) << r.status.message;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(secs, 5.0);
  EXPECT_LT(max_rss_kib() - rss0, 64 * 1024) << "refusing must not allocate the lattice";

  // The simulator ends the run as a planner error; no fallback is invented for a refusal.
  s.sim.duration_s = 1.0;
  const auto run = merge::sim::simulate(s, {});
  EXPECT_EQ(run.end, merge::sim::EndReason::kPlannerError);
  EXPECT_FALSE(run.error.empty());
  EXPECT_EQ(run.fallbacks, 0);

  if (fs::exists(kBin)) {
    TempDir dir("budget");
    merge::scenario::save_scenario(s, dir.path / "s.json");
    const std::string err = (dir.path / "err.txt").string();
    EXPECT_EQ(run_cli("plan " + (dir.path / "s.json").string() + " --out " +
                          (dir.path / "plan.json").string(), "/dev/null", err), 2);
    EXPECT_NE(slurp(err).find("planner refused"), std::string::npos) << slurp(err);
    EXPECT_FALSE(fs::exists(dir.path / "plan.json"));
    EXPECT_EQ(run_cli("simulate " + (dir.path / "s.json").string(), "/dev/null", err), 1);
  }
}

TEST(Extreme, NoVehiclesMergesAtTheSectionStart) {
  Scenario s = coarse_scenario();
  s.name = "empty";
  for (auto kind : {merge::sim::PlannerKind::kDmdp, merge::sim::PlannerKind::kIdm}) {
    const auto run = checked_run(s, kind);
    const auto m = merge::sim::compute_metrics(run, s);
    EXPECT_TRUE(m.merged);
    EXPECT_FALSE(m.entered_prohibited);
    EXPECT_EQ(m.fallbacks, 0);
    EXPECT_GE(m.merge_position_m, s.road.merge_start_m);
    EXPECT_LT(m.merge_position_m, s.road.merge_start_m + 30.0);
    EXPECT_FALSE(m.front.id.size() || m.rear.id.size());
  }
}

// Thirty vehicles at 21 m/s. 45 m apart (40 m bumper gaps) they leave no gap the merge rule
// accepts: an ego of 5 m needs the RSS distance, 20.1 m at 21 m/s, on both sides. 65 m apart
// (60 m gaps) every gap is wide enough.
TEST(Extreme, ThirtyVehicles) {
  for (const double spacing : {45.0, 65.0}) {
    SCOPED_TRACE(spacing);
    Scenario s = coarse_scenario();
    s.name = "thirty";
    for (int i = 0; i < 30; ++i)
      s.vehicles.push_back(vehicle(numbered("v", i), 600.0 - spacing * i, 21.0));
    s.sim.duration_s = 40.0;
    merge::scenario::validate_scenario(s);
    for (auto kind : {merge::sim::PlannerKind::kDmdp, merge::sim::PlannerKind::kIdm}) {
      const auto run = checked_run(s, kind);
      EXPECT_FALSE(run.failed()) << merge::sim::to_string(run.end) << " " << run.error;
      EXPECT_EQ(run.steps.front().vehicles.size(), 30u);
      const auto m = merge::sim::compute_metrics(run, s);
      if (kind == merge::sim::PlannerKind::kDmdp) {
        EXPECT_FALSE(m.entered_prohibited);
        EXPECT_EQ(m.merged, spacing > 50.0);
      }
      EXPECT_FALSE(m.safety.collision);
      if (!m.merged) {
        EXPECT_LT(run.steps.back().l_m, s.road.lane_end_m);
      }
    }
  }
}

TEST(Extreme, SpeedLimitZeroAtTheLaneEndOfAnOpenSection) {
  // No traffic, a short section just before the lane end where the limit reaches 0: the ego slows
  // down with the limit, merges in the section, never above v_max(l).
  Scenario s = coarse_scenario();
  s.name = "limit_zero_open";
  s.road = {500.0, 500.0, 550.0, 27.78};
  s.speed_limit.points = {{0.0, 27.78}, {300.0, 27.78}, {550.0, 0.0}};
  s.sim.duration_s = 80.0;
  merge::scenario::validate_scenario(s);
  const auto run = checked_run(s, merge::sim::PlannerKind::kDmdp);
  EXPECT_FALSE(run.failed());
  EXPECT_TRUE(run.merge.merged);
  for (const auto& r : run.steps) EXPECT_LE(r.v_mps, r.v_max_mps + 1e-6) << "t " << r.t_s;
}

TEST(Extreme, SpeedLimitZeroAtTheLaneEnd) {
  // The ramp's limit falls to 0 at the lane end and the section is blocked: the ego must come to
  // a stop before the end, never above v_max(l), and the run ends by the standstill rule. On this
  // coarse grid (dj dt = 1 m/s^2) the anchored lattice cannot always brake as hard as a_max from
  // an off-grid acceleration, so a few fallback steps may occur: printed, not asserted.
  Scenario s = coarse_scenario();
  s.name = "limit_zero";
  s.speed_limit.points = {{0.0, 27.78}, {300.0, 27.78}, {550.0, 0.0}};
  for (int i = 0; i < 10; ++i)
    s.vehicles.push_back(vehicle(numbered("w", i), 220.0 + 40.0 * i, 0.0));
  s.ego.l_m = 0.0;
  s.ego.v_mps = 20.0;
  s.sim.duration_s = 60.0;
  merge::scenario::validate_scenario(s);
  for (auto kind : {merge::sim::PlannerKind::kDmdp, merge::sim::PlannerKind::kIdm}) {
    const auto run = checked_run(s, kind);
    EXPECT_FALSE(run.failed()) << merge::sim::to_string(run.end);
    EXPECT_FALSE(run.merge.merged);
    EXPECT_LT(run.steps.back().l_m, s.road.lane_end_m);
    EXPECT_EQ(run.end, merge::sim::EndReason::kStandstill);
    if (kind == merge::sim::PlannerKind::kDmdp) {
      for (const auto& r : run.steps) {
        EXPECT_LE(r.v_mps, r.v_max_mps + 1e-6) << "t " << r.t_s;
        if (!r.feasible) std::printf("[ fallback ] t %.1f a %.4f v %.4f l %.4f\n", r.t_s, r.a_mps2, r.v_mps, r.l_m);
      }
    }
  }
}

TEST(Extreme, OneStepHorizon) {
  Scenario s = coarse_scenario();
  s.name = "one_step";
  s.planner.lattice.horizon_steps = 1;
  s.vehicles = {vehicle("v1", 50.0, 22.0), vehicle("v2", -30.0, 22.0)};
  merge::scenario::validate_scenario(s);
  const auto run = checked_run(s, merge::sim::PlannerKind::kDmdp);
  EXPECT_FALSE(run.failed());
  EXPECT_GT(run.steps.size(), 1u);
}

TEST(Extreme, TinyControlPeriodAndStandingEgo) {
  Scenario s = coarse_scenario();
  s.name = "standing";
  s.ego.v_mps = 0.0;
  s.planner.control_period_s = 1e-3;
  s.sim.duration_s = 0.05;
  const auto run = checked_run(s, merge::sim::PlannerKind::kDmdp);
  EXPECT_EQ(run.end, merge::sim::EndReason::kDuration);
}

TEST(NoNaN, FiguresOfAnInfeasibleScenario) {
  if (!fs::exists(kBin)) GTEST_SKIP() << "merge-studio not built";
  Scenario s = coarse_scenario();
  s.name = "start_prohibited";
  s.ego = {300.0, 25.0, 0.5, 5.0};
  s.vehicles = {vehicle("v1", 310.0, 20.0)};
  s.sim.duration_s = 6.0;
  TempDir dir("figures");
  merge::scenario::save_scenario(s, dir.path / "s.json");
  const std::string err = (dir.path / "err.txt").string();
  ASSERT_EQ(run_cli("render " + (dir.path / "s.json").string() + " --size 480x270 --svg --out " +
                        (dir.path / "out").string(), "/dev/null", err), 0) << slurp(err);
  EXPECT_FALSE(text_has_non_finite(slurp(dir.path / "out" / "report.md")));
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir.path / "out")) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    fs::path svg = e.path();
    svg.replace_extension(".svg");  // each figure also as SVG, every number finite
    ASSERT_TRUE(fs::exists(svg)) << svg;
    EXPECT_FALSE(text_has_non_finite(slurp(svg))) << svg;
  }
  EXPECT_GE(pngs, 5);  // the value map needs a feasible plan; without one it is left out
  ASSERT_EQ(run_cli("simulate " + (dir.path / "s.json").string() + " --out " +
                        (dir.path / "run.csv").string(), (dir.path / "m.json").string(), err), 0);
  EXPECT_FALSE(text_has_non_finite(slurp(dir.path / "run.csv")));
  EXPECT_FALSE(text_has_non_finite(slurp(dir.path / "m.json")));
}
