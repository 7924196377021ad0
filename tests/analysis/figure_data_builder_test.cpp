// The figures of the paper's scenario 1, from the real simulator, rendered with DISPLAY unset;
// the outcome and caution texts of the runs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "analysis/figure_data_builder.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/metrics.hpp"
#include "render/render.hpp"

namespace mr = merge::render;

TEST(RenderScenario, PaperScenario1FiguresRenderHeadless) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  const auto file = std::filesystem::path(MERGE_SOURCE_DIR) / "scenarios/paper_scenario1.json";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is missing";
  const auto out = std::filesystem::path(MERGE_BINARY_DIR) / "test_render_out/scenario1";
  const merge::scenario::Scenario s = merge::scenario::load_scenario(file);

  const auto t0 = std::chrono::steady_clock::now();
  std::string err;
  auto ctx = mr::OffscreenContext::create({1600, 900, 0.0f, {}}, &err);
  ASSERT_NE(ctx, nullptr) << err;
  const auto t1 = std::chrono::steady_clock::now();
  const mr::FigureData d = merge::analysis::simulate_figure_data(s);
  const auto t2 = std::chrono::steady_clock::now();
  std::vector<mr::RenderedFigure> figs;
  ASSERT_TRUE(mr::render_to_files(*ctx, d, {}, out.string(), &figs, &err)) << err;
  const auto t3 = std::chrono::steady_clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  // A printed timing, not a timed test (docs/figures.md quotes it).
  std::printf("[ timing ] scenario 1: context %.0f ms, simulation + value map %.0f ms, "
              "%zu figures %.0f ms, total %.0f ms\n",
              ms(t0, t1), ms(t1, t2), figs.size(), ms(t2, t3), ms(t0, t3));
  EXPECT_EQ(figs.size(), 6u);
  for (const auto& f : figs) {
    mr::Image img;
    ASSERT_TRUE(mr::read_png((out / f.file).string(), &img, &err)) << err;
    EXPECT_EQ(img.width, 1600);
    EXPECT_EQ(img.height, 900);
  }

  // The DMDP ego's colour where its trajectory maps (away from the merge marker and its label).
  ASSERT_FALSE(d.egos.empty());
  mr::FigureLayout layout;
  const mr::Image img = mr::render_figure(*ctx, mr::FigureKind::kPositionTime, d, &layout);
  const mr::AxisMap& m = layout.panels.at(0);
  const mr::PlotStyle st = mr::make_style(*ctx);
  const mr::Rgba want{static_cast<std::uint8_t>(st.ego_dmdp.colour & 0xFF),
                      static_cast<std::uint8_t>((st.ego_dmdp.colour >> 8) & 0xFF),
                      static_cast<std::uint8_t>((st.ego_dmdp.colour >> 16) & 0xFF), 255};
  const mr::EgoTrack& e = d.egos.front();
  const ImVec2 merge_px = m.to_pixel(e.merge_t_s, e.merge_l_m);
  int checked = 0;
  for (std::size_t i = e.t_s.size() / 10; i < e.t_s.size(); i += e.t_s.size() / 10) {
    const ImVec2 p = m.to_pixel(e.t_s[i], e.l_m[i]);
    if (std::hypot(p.x - merge_px.x, p.y - merge_px.y) < 300) continue;
    int best = 1000;
    for (int y = -2; y <= 2; ++y)
      for (int x = -2; x <= 2; ++x)
        best = std::min(best, mr::colour_distance(
                                  img.at(static_cast<int>(p.x) + x, static_cast<int>(p.y) + y), want));
    EXPECT_LE(best, 16) << "t = " << e.t_s[i];
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// The banner's outcome names each kind of step that did not execute a verified new plan, with
// its own count and number (it lumped relaxed, backup and unverified steps into one figure).
TEST(OutcomeText, CountsEachKindOfStepApart) {
  merge::sim::Metrics m;
  merge::sim::Run run;
  m.merged = true;
  m.merge_time_s = 11.14;
  m.merge_position_m = 218.4;
  m.front = {"v2", 30.26, 1.52};
  m.rear = {};
  EXPECT_EQ(merge::analysis::outcome_text(m, run),
            "merged at 11.1 s, 218 m; gap ahead 30.3 m (1.5 s) to v2, behind none");
  m.fallbacks = 1;
  m.relaxed_steps = 1;
  m.backup_steps = 2;
  EXPECT_EQ(merge::analysis::outcome_text(m, run),
            "merged at 11.1 s, 218 m; gap ahead 30.3 m (1.5 s) to v2, behind none; 1 fallback; "
            "1 relaxed step; 2 backup steps");
  m = {};
  m.merged = false;
  m.end_reason = "standstill";
  m.unverified_steps = 3;
  EXPECT_EQ(merge::analysis::outcome_text(m, run), "no merge: stood still; 3 unverified steps");
}

// After the merge, what is short of the merge rule's distances without being unsafe is named,
// each with its own figure; nothing when the run kept them (or did not merge: NaN margins).
TEST(CautionText, NamesASpeedAboveTheLimit) {
  merge::sim::Metrics m;
  m.max_speed_excess_mps = 0.005;  // within rounding of the limit
  EXPECT_EQ(merge::analysis::caution_text(m), "");
  m.max_speed_excess_mps = 6.3;
  EXPECT_EQ(merge::analysis::caution_text(m), "above the speed limit by up to 6.3 m/s (22.7 km/h)");
}

// Paper scenario 2's v2 accelerates: the note names it only for a DMDP run with the
// constant-speed prediction that went wrong (unsafe, or steps nothing verified).
TEST(PredictionNote, NamesTheVehiclesThatChangeSpeed) {
  merge::scenario::Scenario s = merge::scenario::load_scenario(
      std::filesystem::path(MERGE_SOURCE_DIR) / "scenarios/paper_scenario2.json");
  ASSERT_EQ(s.vehicles[1].id, "v2");
  ASSERT_EQ(s.vehicles[1].behaviour.kind, merge::scenario::BehaviourKind::kScripted);
  merge::sim::Run run;
  run.planner = merge::sim::PlannerKind::kDmdp;
  merge::sim::Metrics m;
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), "");  // nothing went wrong
  m.unverified_steps = 3;
  const std::string v2 = "v2 changes speed, which the constant-speed prediction does not foresee";
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), v2);
  m.unverified_steps = 0;
  m.safety.unsafe = true;
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), v2);
  s.vehicles[0].behaviour = s.vehicles[1].behaviour;
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m),
            "v1, v2 change speed, which the constant-speed prediction does not foresee");
  run.planner = merge::sim::PlannerKind::kIdm;  // predicts nothing
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), "");
  run.planner = merge::sim::PlannerKind::kDmdp;
  s.planner.prediction.kind = merge::scenario::PredictionKind::kBoundedAcceleration;
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), "");
  s.planner.model = merge::scenario::PlannerModel::kPaper;  // predicts constant speed whatever
  EXPECT_NE(merge::analysis::prediction_note(s, run, m), "");
  s.planner.model = merge::scenario::PlannerModel::kSafe;
  s.planner.prediction.kind = merge::scenario::PredictionKind::kConstantSpeed;
  for (auto& v : s.vehicles) v.behaviour = {};
  EXPECT_EQ(merge::analysis::prediction_note(s, run, m), "");  // exact prediction
}

// A real run: the ego at 27 m/s in paper scenario 2 (tests/data/sim) is unsafe with the
// constant-speed prediction, and its track says why.
TEST(PredictionNote, TheTrackOfAnUnforeseenAccelerationSaysSo) {
  const merge::scenario::Scenario s = merge::scenario::load_scenario(
      std::filesystem::path(MERGE_SOURCE_DIR) / "tests/data/sim/paper2_fast_ego_accelerating_hinderer.json");
  merge::analysis::FigureOptions fo;
  fo.value_map = false;
  std::vector<merge::sim::Run> runs;
  const mr::FigureData d = merge::analysis::simulate_figure_data(s, fo, &runs);
  ASSERT_EQ(d.egos.size(), 2u);
  const merge::sim::Metrics m = merge::sim::compute_metrics(runs[0], s);
  EXPECT_TRUE(m.safety.unsafe || m.unverified_steps > 0);
  EXPECT_NE(d.egos[0].caution_note.find("v2 changes speed"), std::string::npos) << d.egos[0].caution_note;
  EXPECT_EQ(d.egos[1].caution_note.find("changes speed"), std::string::npos) << d.egos[1].caution_note;
}

TEST(CautionText, NamesEachShortfallAfterTheMerge) {
  merge::sim::Metrics m;
  EXPECT_EQ(merge::analysis::caution_text(m), "");  // no merge: the margins are NaN
  m.safety.min_rss_margin_front_m = 4.8;
  m.safety.min_rss_margin_rear_m = 0.0;
  EXPECT_EQ(merge::analysis::caution_text(m), "");  // exactly the RSS distance is kept
  m.safety.min_rss_margin_rear_m = -3.24;
  EXPECT_EQ(merge::analysis::caution_text(m), "follower within its RSS distance (3.2 m short)");
  m.safety.min_rss_margin_front_m = -0.06;
  m.safety.prohibited_steps_after_merge = 1;
  EXPECT_EQ(merge::analysis::caution_text(m),
            "1 step in a prohibited zone after the merge; leader within its RSS distance (0.1 m "
            "short); follower within its RSS distance (3.2 m short)");
}

// A fast follower (28 m/s from 150 m behind, the ego's target-lane limit 27.78 m/s): the IDM
// baseline merges ahead of it and the follower comes within its RSS distance, which is no
// collision and no prohibited zone: safe by the metrics, but its track says so. The DMDP run
// lets it pass and merges behind it.
TEST(CautionText, TheIdmRunAheadOfAFastFollowerIsFlagged) {
  merge::scenario::Scenario s = merge::scenario::load_scenario(
      std::filesystem::path(MERGE_SOURCE_DIR) / "scenarios/paper_scenario1.json");
  ASSERT_EQ(s.vehicles.size(), 2u);
  s.vehicles[1].l_m = -150;
  s.vehicles[1].v_mps = 28;
  s.planner.lattice.horizon_steps = 10;  // 5 s: a quarter of the plans' cost, the same outcomes
  merge::analysis::FigureOptions fo;
  fo.value_map = false;
  std::vector<merge::sim::Run> runs;
  const mr::FigureData d = merge::analysis::simulate_figure_data(s, fo, &runs);
  ASSERT_EQ(d.egos.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const merge::sim::Metrics m = merge::sim::compute_metrics(runs[i], s);
    ASSERT_TRUE(m.merged) << d.egos[i].planner;
    EXPECT_FALSE(m.safety.unsafe) << d.egos[i].planner;
    EXPECT_EQ(d.egos[i].caution_note.empty(), !(m.safety.min_rss_margin_rear_m < 0)) << d.egos[i].planner;
  }
  EXPECT_EQ(d.egos[0].caution_note, "") << d.egos[0].planner;
  EXPECT_NE(d.egos[1].caution_note.find("follower within its RSS distance ("), std::string::npos)
      << d.egos[1].planner << ": " << d.egos[1].caution_note;
}
