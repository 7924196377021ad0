// Tuning sweeps in the GUI: the field chosen in the Sweep tab is swept in the background, each
// point is the DMDP closed loop of that variant (the same as a run of the variant itself), and a
// click on a point opens the variant.
#include <gtest/gtest.h>

#include <cmath>
#include <chrono>
#include <filesystem>
#include <thread>

#include "merge/sim/metrics.hpp"
#include "merge/study/planner_pair.hpp"
#include "script_fixture.hpp"
#include "sweep.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

namespace {

/// The points of two values, from..to, of the light scenario's field at `pointer`, once both
/// are finished (within 2 min).
std::vector<gui::SweepPoint> two_points(const std::string& pointer, double from, double to,
                                        bool kmh = true) {
  gui::SweepSpec sp;
  sp.pointer = pointer;
  sp.from = from;
  sp.to = to;
  sp.count = 2;
  sp.speeds_in_kmh = kmh;
  gui::SweepJob job(light_scenario(), sp);
  for (int i = 0; i < 1200 && !job.done(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(job.done());
  return job.points();
}

/// Script lines that open the light scenario (written in dir) and sweep its ego speed over two
/// values typed in the UI's unit (km/h: 57.6 and 86.4 are 16 and 24 m/s; the scenario is at 20).
std::string two_speed_sweep(const std::string& dir) {
  auto typed = [](const std::string& item, const std::string& text) {
    return type_into(item, text) + "key enter\n";
  };
  return "open " + write_light(dir) + "\nwait_idle 300\n"
         "click_item tab:Sweep\nwait 2\n"
         "click_item \"sweep field:/ego/v_mps\"\nwait 2\n" +
         typed("Sweep from", "57.6") + typed("Sweep to", "86.4") + typed("Values/input", "2") +
         "click_item \"Run sweep\"\nwait 2\n"
         "wait_idle 600\n";
}

}  // namespace

TEST(GuiSweep, ValuesAreEvenlySpacedEndsIncluded) {
  gui::SweepSpec sp;
  sp.from = 10;
  sp.to = 20;
  sp.count = 5;
  EXPECT_EQ(gui::sweep_values(sp), (std::vector<double>{10, 12.5, 15, 17.5, 20}));
  sp.count = 1;  // at least the two ends
  EXPECT_EQ(gui::sweep_values(sp).size(), 2u);
}

TEST(GuiSweep, SweepInTheGuiMatchesRunsOfTheVariantsAndOpensOne) {
  const std::string dir = temp_dir("sweep");
  // Two values of the ego speed, then a click on the second point opens that variant.
  const std::string body = two_speed_sweep(dir) +
                           "assert_state sweep_points == 2\n"
                           "assert_state undo == 0\n"  // a sweep edits nothing
                           "wait 2\nclick_item \"sweep point:1\"\nwait 2\n"
                           "assert_model /ego/v_mps ~ 24 1e-9\n"
                           "assert_state undo == 1\n"
                           "assert_state status contains \"= 86.4 km/h\"\n";
  std::vector<gui::SweepPoint> pts;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) { pts = app.sweep->points(); }), 0);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].value, 16.0, 1e-9);  // the file's unit, m/s
  EXPECT_NEAR(pts[1].value, 24.0, 1e-9);
  const scenario::Scenario base = light_scenario();
  for (const auto& p : pts) {  // each point is the closed loop of its variant
    scenario::Scenario v = base;
    v.ego.v_mps = p.value;  // the variant the GUI ran
    const sim::Run run = study::run_planner(v, study::planner_of(v));
    const sim::Metrics m = sim::compute_metrics(run, v);
    EXPECT_EQ(p.merged, m.merged) << p.value;
    if (m.merged) {
      EXPECT_DOUBLE_EQ(p.merge_time_s, m.merge_time_s) << p.value;
    }
    EXPECT_DOUBLE_EQ(p.rms_jerk_mps3, m.rms_jerk_mps3) << p.value;
  }
  fs::remove_all(dir);
}

// After an edit beyond the swept field the sweep says it is of the scenario as it was swept, and
// a click opens the variant plotted (of that scenario), not the edited scenario with the value.
TEST(GuiSweep, AnEditedScenarioMarksTheSweepStaleAndAClickOpensThePlottedVariant) {
  const std::string dir = temp_dir("sweepstale");
  const double l0 = light_scenario().ego.l_m;
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item tab:Sweep\nwait 2\n"
                           "click_item \"sweep field:/ego/v_mps\"\nwait 2\n" +
                           type_into("Sweep from", "57.6") + "key enter\n" +
                           type_into("Sweep to", "86.4") + "key enter\n" +
                           type_into("Values/input", "2") + "key enter\n"
                           "click_item \"Run sweep\"\nwait 2\nwait_idle 600\n"
                           "assert_state sweep_stale == false\n"
                           "click_item \"sweep point:1\"\nwait 2\n"  // a variant: not stale
                           "assert_state sweep_stale == false\n"
                           "set /ego/l_m " + std::to_string(l0 + 10) + "\nwait 2\n"
                           "assert_state sweep_stale == true\n"
                           "assert_item \"sweep stale note\"\n"
                           "click_item \"sweep point:0\"\nwait 2\n"
                           "assert_model /ego/v_mps ~ 16 1e-9\n"
                           "assert_model /ego/l_m ~ " + std::to_string(l0) + " 1e-9\n"
                           "assert_state status contains \"as it was swept\"\n"
                           "assert_state sweep_stale == false\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

// A variant the format refuses is named as the editor names the field, with the units: the
// light scenario's ego at 30 m/s starts above the 100 km/h limit.
// A variant above the ramp's limit at the ego names the field as on screen and tells both speeds
// in the UI's unit (the file's limit is 27.78 m/s, 100.008 km/h).
TEST(GuiSweep, ARefusedVariantNamesTheFieldAsOnScreen) {
  for (const bool kmh : {true, false}) {
    const std::vector<gui::SweepPoint> pts = two_points("/ego/v_mps", 20, 30, kmh);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].error, "");
    EXPECT_EQ(pts[1].error, std::string("Ego speed: must be <= the speed limit at the ego's position, v_max(0 m) = ") +
                                (kmh ? "100 km/h, got 108 km/h" : "27.78 m/s, got 30 m/s") + " (/ego/v_mps)");
  }
}

// A variant above the planner's speed cap names the cap by its label and tells both speeds in
// the UI's unit (the light scenario's ego starts at 20 m/s).
TEST(GuiSweep, ARefusedVariantTellsTheSpeedCapInTheUisUnit) {
  for (const bool kmh : {true, false}) {
    const std::vector<gui::SweepPoint> pts = two_points("/planner/lattice/v_cap_mps", 10, 15, kmh);
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].error, kmh ? "Ego speed: must be <= Speed cap (Planner tab) = 36 km/h, got 72 km/h (/ego/v_mps)"
                                : "Ego speed: must be <= Speed cap (Planner tab) = 10 m/s, got 20 m/s (/ego/v_mps)");
  }
}

// Choosing a field proposes its value -/+ 50 %, but only values the scenario accepts: the ego
// speed of paper scenario 1 (80 km/h) up to the ramp's limit at the ego (100 km/h, 27.78 m/s),
// not 120 km/h, which the sweep then refused; the merge start (200 m) up to merge-by (250 m); a
// negative field keeps from <= to. Every value of a sweep over the range is a valid scenario.
TEST(GuiSweep, TheProposedRangeHoldsOnlyValuesTheScenarioAccepts) {
  const scenario::Scenario s = scenario::load_scenario(kSource + "/scenarios/paper_scenario1.json");
  ASSERT_DOUBLE_EQ(s.speed_limit.at(s.ego.l_m), 27.78);
  ASSERT_DOUBLE_EQ(s.road.merge_by_m, 250.0);
  const gui::SweepRange speed = gui::proposed_range(s, "/ego/v_mps");
  EXPECT_NEAR(speed.from, s.ego.v_mps / 2, 1e-12);  // 40 km/h is valid: kept as proposed
  EXPECT_NEAR(speed.to, 27.78, 1e-4);
  const gui::SweepRange start = gui::proposed_range(s, "/road/merge_start_m");
  EXPECT_NEAR(start.from, 100.0, 1e-12);
  EXPECT_NEAR(start.to, 250.0, 1e-3);
  const gui::SweepRange rear = gui::proposed_range(s, "/vehicles/0/zones/cr_m");
  EXPECT_LT(rear.from, rear.to);
  EXPECT_NEAR(rear.from, 1.5 * s.vehicles[0].zones.offsets.cr_m, 1e-12);
  for (const auto& [pointer, r] : {std::pair{"/ego/v_mps", speed}, std::pair{"/road/merge_start_m", start},
                                   std::pair{"/vehicles/0/zones/cr_m", rear}}) {
    gui::SweepSpec sp;
    sp.pointer = pointer;
    sp.from = r.from;
    sp.to = r.to;
    sp.count = 9;
    for (double v : gui::sweep_values(sp)) EXPECT_NO_THROW(gui::sweep_variant(s, pointer, v)) << pointer << " = " << v;
  }
}

// The proposal is shown rounded inwards in the UI's unit: paper scenario 1's ego speed (80 km/h
// under a limit of 27.78 m/s = 100.008 km/h) proposes 40 to 100 km/h, and every value of a sweep
// over the rounded range is still accepted. By hand: the fewest decimals that keep 90 % of the
// width, never outside the range.
TEST(GuiSweep, TheProposedRangeIsRoundedInwardsInTheUnitShown) {
  const auto near = [](gui::SweepRange r, double from, double to) {
    return std::abs(r.from - from) < 1e-9 && std::abs(r.to - to) < 1e-9;
  };
  EXPECT_TRUE(near(gui::rounded_inward({10.0, 27.78}, 3.6), 10.0, 100.0 / 3.6));
  EXPECT_TRUE(near(gui::rounded_inward({0.5, 1.5}, 1.0), 0.5, 1.5));        // 1 to 1 is too narrow
  EXPECT_TRUE(near(gui::rounded_inward({-52.5, -17.5}, 1.0), -52.0, -18.0));
  EXPECT_TRUE(near(gui::rounded_inward({0.0125, 0.0375}, 1.0), 0.013, 0.037));
  EXPECT_TRUE(near(gui::rounded_inward({0.01251, 0.01252}, 1.0), 0.01251, 0.01252));  // kept
  for (double f : {1.0, 3.6}) {
    const gui::SweepRange r{12.3456789, 27.7799};
    const gui::SweepRange q = gui::rounded_inward(r, f);
    EXPECT_GE(q.from, r.from);
    EXPECT_LE(q.to, r.to);
  }

  const scenario::Scenario s = scenario::load_scenario(kSource + "/scenarios/paper_scenario1.json");
  const gui::SweepRange speed = gui::rounded_inward(gui::proposed_range(s, "/ego/v_mps"), 3.6);
  EXPECT_NEAR(speed.from * 3.6, 40.0, 1e-9);
  EXPECT_NEAR(speed.to * 3.6, 100.0, 1e-9);
  gui::SweepSpec sp;
  sp.pointer = "/ego/v_mps";
  sp.from = speed.from;
  sp.to = speed.to;
  sp.count = 9;
  for (double v : gui::sweep_values(sp)) EXPECT_NO_THROW(gui::sweep_variant(s, sp.pointer, v)) << v;
}

// Choosing the field in the Sweep panel proposes that rounded range (the UI's unit is km/h).
TEST(GuiSweep, ChoosingAFieldProposesTheRoundedRange) {
  const std::string dir = temp_dir("sweep_range");
  const std::string body = "open " + kSource + "/scenarios/paper_scenario1.json\nwait 2\n"
                           "click_item tab:Sweep\nwait 2\n"
                           "click_item \"sweep field:/ego/v_mps\"\nwait 2\n";
  double from = 0, to = 0;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              from = app.sweep_spec.from;
              to = app.sweep_spec.to;
            }),
            0);
  EXPECT_NEAR(from * 3.6, 40.0, 1e-9);
  EXPECT_NEAR(to * 3.6, 100.0, 1e-9);  // not the limit's 100.008 km/h
  fs::remove_all(dir);
}

// The document's own point is drawn on the sweep plot, at its value of the swept field and its
// DMDP run's metric (a run computed here, apart from the GUI); a click that opens a variant moves
// it onto that variant's point; after an edit of another field (the sweep is stale) it is gone.
TEST(GuiSweep, TheScenariosOwnPointIsOnThePlotWhileItIsAVariant) {
  const std::string dir = temp_dir("sweepcur");
  const std::string run_sweep = two_speed_sweep(dir) + "wait 2\nassert_item \"sweep current\"\n";
  struct Seen {
    double x = NAN, y = NAN;  // the diamond in data coordinates
    bool drawn = false;
    std::vector<gui::SweepPoint> pts;
  };
  auto look = [](Seen& seen) {
    return [&seen](gui::AppState& app) {
      seen.pts = app.sweep->points();
      const auto it = app.items.find("sweep current");
      seen.drawn = it != app.items.end() && it->second.frame == app.frame;
      if (!seen.drawn) return;
      const auto& map = app.plots.at("sweep");
      seen.x = map.x_of((it->second.min.x + it->second.max.x) / 2);
      seen.y = map.y_of((it->second.min.y + it->second.max.y) / 2);
    };
  };
  // The light scenario itself: 20 m/s = 72 km/h, between the two points.
  Seen own;
  ASSERT_EQ(run_script_text(dir, run_sweep, look(own)), 0);
  const scenario::Scenario base = light_scenario();
  const sim::Metrics m = sim::compute_metrics(study::run_planner(base, study::planner_of(base)), base);
  ASSERT_TRUE(m.merged);
  ASSERT_TRUE(own.drawn);
  EXPECT_NEAR(own.x, 72.0, 0.05);  // km/h, to a pixel
  EXPECT_NEAR(own.y, m.merge_time_s, 0.05);
  // The second point opened: the diamond on it.
  Seen opened;
  ASSERT_EQ(run_script_text(dir, run_sweep + "click_item \"sweep point:1\"\nwait 2\nwait_idle 300\nwait 2\n",
                            look(opened)),
            0);
  ASSERT_EQ(opened.pts.size(), 2u);
  ASSERT_TRUE(opened.drawn);
  EXPECT_NEAR(opened.x, 86.4, 0.05);
  EXPECT_NEAR(opened.y, opened.pts[1].merge_time_s, 0.05);
  // Another field edited: no point of its own on this sweep's plot.
  Seen stale;
  ASSERT_EQ(run_script_text(dir, run_sweep + "set /vehicles/0/v_mps 21\nwait 2\nwait_idle 300\nwait 2\n",
                            look(stale)),
            0);
  EXPECT_FALSE(stale.drawn);
  fs::remove_all(dir);
}
