// The replay world: the traffic of a recorded run, the ego exactly as commanded. A run of the
// internal world (whose vehicles never react to the ego) replayed with the same planner is that
// run again, step for step; the replayed samples are the recorded ones, gaps included; a
// recording that does not fit the scenario is refused, saying why.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/replay_world.hpp"
#include "merge/sim/simulator.hpp"
#include "same_run.hpp"
#include "shipped_scenario.hpp"

using namespace merge;
using merge::testing::load_shipped_coarse;
using merge::testing::expect_same_run;
using merge::testing::expect_same_sample;

namespace {

void expect_replay_reproduces(const std::string& file, sim::PlannerKind planner) {
  const scenario::Scenario s = load_shipped_coarse(file);
  sim::SimOptions o;
  o.planner = planner;
  const sim::Run recorded = sim::simulate(s, o);
  ASSERT_FALSE(recorded.failed()) << file << ": " << recorded.error;
  const auto world = sim::replay_world(s, recorded);
  const sim::Run replayed = sim::simulate(s, *world, o);
  SCOPED_TRACE(file);
  expect_same_run(recorded, replayed);
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Four steps of 0.1 s; vehicle "late" appears at step 2, vehicle "gone" leaves after step 1.
sim::Run hand_recording(const scenario::Scenario& s) {
  sim::Run run;
  run.scenario_name = s.name;
  run.vehicles.resize(2);
  run.vehicles[0].id = "gone";
  run.vehicles[1].id = "late";
  const sim::VehicleSample nan{kNaN, kNaN, kNaN};
  const std::vector<std::vector<sim::VehicleSample>> samples{
      {{50.0, 22.0, 0.0}, nan},
      {{52.2, 22.1, 1.0}, nan},
      {nan, {-80.0, 30.0, -0.5}},
      {nan, {-77.0, 29.95, -0.5}}};
  for (std::size_t k = 0; k < samples.size(); ++k) {
    sim::StepRecord r;
    r.t_s = static_cast<double>(k) * 0.1;
    r.vehicles = samples[k];
    run.steps.push_back(r);
  }
  return run;
}

std::string refusal(const scenario::Scenario& s, const sim::Run& recorded) {
  try {
    (void)sim::replay_world(s, recorded);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(ReplayWorld, AnInternalRunReplayedWithTheSamePlannerIsThatRunAgain) {
  // Scenario 2's second vehicle accelerates (a scripted behaviour): the replay must take the
  // recorded samples of each step, not a constant-speed extrapolation.
  expect_replay_reproduces("paper_scenario2.json", sim::PlannerKind::kDmdp);
  expect_replay_reproduces("paper_scenario1.json", sim::PlannerKind::kDmdp);
  expect_replay_reproduces("three_gaps.json", sim::PlannerKind::kDmdp);
  expect_replay_reproduces("paper_scenario2.json", sim::PlannerKind::kIdm);
}

TEST(ReplayWorld, TheSamplesAreTheRecordedOnesAndTheEgoMovesAsCommanded) {
  const scenario::Scenario s = load_shipped_coarse("paper_scenario1.json");
  const sim::Run recorded = hand_recording(s);
  const auto world = sim::replay_world(s, recorded);
  ASSERT_EQ(world->vehicles().size(), 2u);
  EXPECT_EQ(world->vehicles()[0].id, "gone");
  EXPECT_EQ(world->vehicles()[1].id, "late");
  EXPECT_FALSE(world->drives_ego());

  sim::Observation o = world->start();
  EXPECT_EQ(o.ego.l_m, s.ego.l_m);  // the scenario's initial state
  EXPECT_EQ(o.ego.v_mps, s.ego.v_mps);
  EXPECT_EQ(o.ego.a_mps2, s.ego.a_mps2);
  for (std::size_t k = 0;; ++k) {
    ASSERT_EQ(o.vehicles.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i)
      expect_same_sample(o.vehicles[i], recorded.steps[k].vehicles[i],
                         "step " + std::to_string(k) + ", vehicle " + std::to_string(i));
    EXPECT_LT(o.collision_with, 0);
    EXPECT_FALSE(o.stopped_at_lane_end);
    EXPECT_FALSE(o.ego_left);
    EXPECT_EQ(o.last, k + 1 == recorded.steps.size());
    if (o.last) break;
    const sim::EgoKinematics next{0.5 - 0.1 * static_cast<double>(k), 20.0 + static_cast<double>(k),
                                  3.0 * static_cast<double>(k)};
    o = world->advance({next, k == 1});
    EXPECT_EQ(o.ego.a_mps2, next.a_mps2);
    EXPECT_EQ(o.ego.v_mps, next.v_mps);
    EXPECT_EQ(o.ego.l_m, next.l_m);
  }
  EXPECT_THROW(world->advance({}), std::out_of_range);
}

TEST(ReplayWorld, TheClosedLoopRecordsTheReplayedTrafficWithItsGaps) {
  // The internal run of scenario 1 with its rear vehicle absent for the first 2 s and its front
  // vehicle gone after 10 s: the replayed run has exactly these samples at every step.
  const scenario::Scenario s = load_shipped_coarse("paper_scenario1.json");
  sim::Run recorded = sim::simulate(s);
  ASSERT_EQ(recorded.vehicles.size(), 2u);
  ASSERT_GT(recorded.steps.size(), 100u);
  for (std::size_t k = 0; k < recorded.steps.size(); ++k) {
    if (k < 20) recorded.steps[k].vehicles[1] = sim::absent_sample();
    if (k > 100) recorded.steps[k].vehicles[0] = sim::absent_sample();
  }
  const auto world = sim::replay_world(s, recorded);
  const sim::Run replayed = sim::simulate(s, *world);
  ASSERT_LE(replayed.steps.size(), recorded.steps.size());
  if (replayed.steps.size() == recorded.steps.size() && replayed.end != recorded.end) {
    EXPECT_EQ(replayed.end, sim::EndReason::kRecordingEnd);
  }
  ASSERT_GT(replayed.steps.size(), 100u);
  ASSERT_EQ(replayed.vehicles.size(), 2u);
  EXPECT_EQ(replayed.vehicles[1].id, recorded.vehicles[1].id);
  for (std::size_t k = 0; k < replayed.steps.size(); ++k)
    for (std::size_t i = 0; i < 2; ++i)
      expect_same_sample(replayed.steps[k].vehicles[i], recorded.steps[k].vehicles[i],
                         "step " + std::to_string(k) + ", vehicle " + std::to_string(i));
}

TEST(ReplayWorld, TheRunEndsAtTheRecordingsEnd) {
  // Scenario 1's run ends 10 s after the merge; its first 5 s replayed end at 5 s, saying why.
  const scenario::Scenario s = load_shipped_coarse("paper_scenario1.json");
  sim::Run recorded = sim::simulate(s);
  ASSERT_EQ(recorded.end, sim::EndReason::kAfterMerge);
  ASSERT_GT(recorded.steps.size(), 51u);
  recorded.steps.resize(51);
  const auto world = sim::replay_world(s, recorded);
  const sim::Run replayed = sim::simulate(s, *world);
  EXPECT_EQ(replayed.end, sim::EndReason::kRecordingEnd);
  EXPECT_STREQ(sim::to_string(replayed.end), "recording_end");
  ASSERT_EQ(replayed.steps.size(), 51u);
  EXPECT_DOUBLE_EQ(replayed.steps.back().t_s, 5.0);
  EXPECT_FALSE(replayed.steps.back().planned);
  EXPECT_FALSE(replayed.failed());
}

TEST(ReplayWorld, ARecordingThatDoesNotFitTheScenarioIsRefused) {
  const scenario::Scenario s = load_shipped_coarse("paper_scenario1.json");
  const sim::Run recorded = hand_recording(s);

  scenario::Scenario other = s;
  other.name = "another scenario";
  EXPECT_NE(refusal(other, recorded).find("is of scenario '" + s.name + "', not of 'another scenario'"),
            std::string::npos)
      << refusal(other, recorded);

  scenario::Scenario slower = s;
  slower.planner.control_period_s = 0.2;
  const std::string period = refusal(slower, recorded);
  EXPECT_NE(period.find("step 1 is at t = 0.1 s"), std::string::npos) << period;
  EXPECT_NE(period.find("planner.control_period_s = 0.2 s"), std::string::npos) << period;

  sim::Run short_sample = recorded;
  short_sample.steps[2].vehicles.pop_back();
  EXPECT_NE(refusal(s, short_sample).find("step 2 has 1 vehicle samples, the run has 2 vehicles"),
            std::string::npos)
      << refusal(s, short_sample);

  sim::Run empty = recorded;
  empty.steps.clear();
  EXPECT_NE(refusal(s, empty).find("has no steps"), std::string::npos) << refusal(s, empty);
}
