// The closed-loop safety property where users run the planner (docs/safety.md): generated
// scenarios (merge/study/scenario_generator.hpp: 0-8 vehicles ahead of and behind the ego,
// offset and headway zones, 1-3 point speed limits, every scenario with a safe solution shown
// by a witness motion, none dropped), the DMDP ego of the safe model at its defaults, on the
// shipped grid R1, the exact grid R0 and the coarse grid. Unsafe: inside a real prohibited zone
// before the merge (l >= merge start), at the lane end unmerged, or a collision after the merge;
// measured by the simulator on the real vehicles, not by the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/study/planner_config.hpp"
#include "merge/study/safety_campaign.hpp"
#include "../sanitizers.hpp"

using namespace merge;

namespace {

// Under the sanitizers the same property on fewer runs (tests/sanitizers.hpp).
int runs_for(int full, int divisor) { return test::count_for(full, divisor); }

study::PlannerConfig planner(sim::PlannerKind kind,
                               scenario::PlannerModel model = scenario::PlannerModel::kSafe,
                               bool bounded = false) {
  study::PlannerConfig p;
  p.kind = kind;
  p.model = model;
  if (bounded) p.prediction.kind = scenario::PredictionKind::kBoundedAcceleration;
  return p;
}

study::CampaignResult campaign(const std::string& grid, int runs, std::uint64_t seed,
                               std::vector<study::PlannerConfig> planners,
                               study::TrafficKind traffic = study::TrafficKind::kConstant) {
  study::CampaignOptions o;
  o.grid = grid;
  o.runs = runs;
  o.first_seed = seed;
  o.generator.traffic = traffic;
  o.planners = std::move(planners);
  const study::CampaignResult r = study::run_campaign(o);
  std::printf("[ safety ] grid %s, %d runs from seed %llu, %s traffic, %.1f s\n%s", grid.c_str(),
              runs, static_cast<unsigned long long>(seed), study::to_string(traffic), r.wall_s,
              study::summary_markdown(r).c_str());
  std::printf("[ safety ] first plans with no safe sequence: paper %d, safe model %d\n",
              r.paper_first_plan_infeasible, r.safe_first_plan_infeasible);
  return r;
}

// The seeds of the unsafe runs of planner i, for the failure message.
std::string unsafe_seeds(const study::CampaignResult& r, int i) {
  std::string out;
  for (const auto& s : r.scenarios)
    for (const auto& run : s.runs)
      if (run.planner == i && run.metrics.safety.unsafe) out += ' ' + std::to_string(run.seed);
  return out.empty() ? " none" : out;
}

void expect_safe(const study::CampaignResult& r, int i) {
  const study::PlannerSummary& p = r.summaries[static_cast<std::size_t>(i)];
  EXPECT_EQ(p.unsafe, 0) << p.label << ": unsafe seeds" << unsafe_seeds(r, i);
  EXPECT_EQ(p.prohibited_before_merge, 0);
  EXPECT_EQ(p.lane_end, 0);
  EXPECT_EQ(p.collisions, 0);
  EXPECT_EQ(p.prohibited_after_merge, 0) << p.label << ": too close after the merge";
}

}  // namespace

TEST(Safety, CoarseGridConstantSpeedTraffic) {
  const auto r = campaign("coarse", runs_for(1000, 40), 1,
                          {planner(sim::PlannerKind::kDmdp), planner(sim::PlannerKind::kIdm),
                           planner(sim::PlannerKind::kDmdp, scenario::PlannerModel::kPaper)});
  expect_safe(r, 0);
  // Liveness: the safe planner merges at least as often as the IDM baseline on the same runs;
  // where the IDM ego merged safely and it did not, the scenario is of the one class
  // docs/safety.md explains: at the IDM merge, the ramp's limit was below the speed of the new
  // follower, so holding the limit after entering the section would be caught from behind (the
  // safe model's continuations keep the speed until the merge).
  EXPECT_GE(r.summaries[0].merged, r.summaries[1].merged);
  int shortfall = 0, unexplained = 0;
  for (const auto& s : r.scenarios) {
    const sim::Metrics& dmdp = s.runs[0].metrics;
    const sim::Metrics& idm = s.runs[1].metrics;
    if (!idm.merged || idm.safety.unsafe || dmdp.merged) continue;
    ++shortfall;
    const scenario::Scenario& sc = s.generated.scenario;
    double follower_v = 0.0;
    for (const auto& v : sc.vehicles)
      if (v.id == idm.rear.id) follower_v = sim::VehicleMotion(v).at(idm.merge_time_s).v_mps;
    const double limit = sc.speed_limit.at(idm.merge_position_m);
    const bool explained = limit < follower_v;
    unexplained += !explained;
    std::printf("[ safety ] seed %llu: IDM merged safely at %.1f m, the safe planner did not (%s);"
                " ramp limit there %.1f m/s, new follower %.1f m/s%s\n",
                static_cast<unsigned long long>(s.runs[0].seed), idm.merge_position_m,
                dmdp.end_reason.c_str(), limit, follower_v, explained ? "" : " UNEXPLAINED");
  }
  EXPECT_EQ(unexplained, 0);
  EXPECT_LE(shortfall, (r.summaries[0].runs + 99) / 100);  // at most 1 %
}

TEST(Safety, ShippedGridR1ConstantSpeedTraffic) {
  const auto r = campaign("R1", runs_for(300, 100), 10001, {planner(sim::PlannerKind::kDmdp)});
  expect_safe(r, 0);
}

TEST(Safety, ExactGridR0ConstantSpeedTraffic) {
  const auto r = campaign("R0", runs_for(100, 50), 20001, {planner(sim::PlannerKind::kDmdp)});
  expect_safe(r, 0);
}

// Traffic that changes speed within the bounds the robust prediction assumes (2 m/s^2).
TEST(Safety, BoundedPredictionAgainstTrafficWithinItsBounds) {
  const auto r = campaign("coarse", runs_for(300, 20), 30001,
                          {planner(sim::PlannerKind::kDmdp, scenario::PlannerModel::kSafe, true),
                           planner(sim::PlannerKind::kDmdp)},
                          study::TrafficKind::kWithinBounds);
  expect_safe(r, 0);
}

// Beyond the bounds no prediction of this kind can promise the property; the ego with the
// bounded prediction must still never be the vehicle that runs into another. (With the
// constant-speed prediction it can be: a leader braking at 5 m/s^2, harder than the ego's
// a_max of 2 m/s^2, is counted, not asserted.)
TEST(Safety, TrafficBeyondTheBoundsNeverHasTheEgoRunIntoAnother) {
  const auto r = campaign("coarse", runs_for(300, 20), 40001,
                          {planner(sim::PlannerKind::kDmdp, scenario::PlannerModel::kSafe, true),
                           planner(sim::PlannerKind::kDmdp)},
                          study::TrafficKind::kBeyondBounds);
  EXPECT_EQ(r.summaries[0].ego_at_fault, 0) << r.summaries[0].label;
}

// Every scenario kept in tests/data/safety (failures found once, by seed and grid) runs clean.
TEST(Safety, RegressionScenariosRunClean) {
  const std::filesystem::path dir = std::string(MERGE_SOURCE_DIR) + "/tests/data/safety";
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".json") continue;
    ++files;
    const scenario::Scenario s = scenario::load_scenario(e.path());
    const sim::Metrics m = sim::compute_metrics(sim::simulate(s), s);
    EXPECT_FALSE(m.safety.unsafe) << e.path();
    EXPECT_EQ(m.safety.prohibited_steps_after_merge, 0) << e.path();
  }
  EXPECT_GT(files, 0);
}

// A campaign's workers keep one planner each from scenario to scenario: every run's metrics are
// what a run of its own, with a fresh planner, gives (plan times aside), whichever worker and
// whatever scenarios before it.
TEST(Safety, ACampaignsRunsAreThoseOfFreshPlanners) {
  study::CampaignOptions o;
  o.grid = "coarse";
  o.runs = test::count_for(8, 4);
  o.first_seed = 50001;
  o.planners = {planner(sim::PlannerKind::kDmdp), planner(sim::PlannerKind::kIdm)};
  const auto without_times = [](const sim::Metrics& m) {
    nlohmann::json j = sim::metrics_to_json(m);
    for (const char* k : {"plan_ms_min", "plan_ms_avg", "plan_ms_max", "plan_ms_p99"}) j.erase(k);
    return j;
  };
  for (const int jobs : {1, 2}) {
    o.jobs = jobs;
    const study::CampaignResult r = study::run_campaign(o);
    ASSERT_EQ(r.scenarios.size(), static_cast<std::size_t>(o.runs));
    for (const study::ScenarioOutcome& s : r.scenarios)
      for (const study::RunOutcome& run : s.runs) {
        const study::PlannerConfig& p = o.planners[static_cast<std::size_t>(run.planner)];
        const scenario::Scenario& sc = s.generated.scenario;
        const sim::Metrics fresh = sim::compute_metrics(study::run_planner(sc, p), study::configured(sc, p));
        EXPECT_EQ(without_times(run.metrics), without_times(fresh))
            << "seed " << run.seed << ", " << p.label() << ", " << jobs << " job(s)";
      }
  }
}
