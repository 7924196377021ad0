// A/B comparison: a pinned result is drawn under the current one in every figure, unchanged by
// later edits, and the Metrics tab gives A's values and the differences; another scenario file
// can be pinned as A.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "merge/study/planner_pair.hpp"
#include "render/image.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

TEST(GuiPin, PinnedResultIsDrawnAsGhostsAndComparedInTheMetrics) {
  const std::string dir = temp_dir("pin");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item \"Pin as A\"\nwait 1\n"
                           "assert_state pinned == true\n"
                           "set /ego/v_mps 16\nwait_idle 300\n"
                           // every metric's name in full beside the six columns (1280 px)
                           "click_item tab:Metrics\nwait 3\n"
                           "assert_state metric_names_clipped == 0\n";
  std::vector<render::EgoTrack> egos;
  std::vector<double> pinned_t;
  render::MetricTable table;
  double now_merge = 0, a_merge = 0;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              egos = gui::display_figures(app)->egos;
              pinned_t = app.pin.a.egos.at(0).t_s;
              now_merge = app.result->figures.egos.at(0).merge_t_s;
              a_merge = app.pin.a.egos.at(0).merge_t_s;
              table = gui::compared_metrics(app.result->figures.metrics, app.pin.a.metrics);
            }),
            0);
  ASSERT_EQ(egos.size(), 4u);  // DMDP, IDM, then A's DMDP and IDM
  EXPECT_FALSE(egos[0].ghost);
  EXPECT_TRUE(egos[2].ghost);
  EXPECT_EQ(egos[2].planner, "A: DMDP");
  EXPECT_EQ(egos[2].t_s, pinned_t);  // A is the run before the edit...
  EXPECT_NE(egos[0].l_m, egos[2].l_m);  // ...and differs from the current one
  ASSERT_EQ(table.columns.size(), 6u);
  EXPECT_EQ(table.columns[2], "A: DMDP");
  for (const auto& r : table.rows)
    if (r.name == "merge time [s]") {
      ASSERT_EQ(r.values.size(), 6u);
      EXPECT_NEAR(std::atof(r.values[4].c_str()), now_merge - a_merge, 0.051);  // rounded to 0.1
    }
  fs::remove_all(dir);
}

// "Compare with file": another scenario file is planned in the background and pinned as A; the
// open document is untouched, A is that file's own closed loop, and a bad file names itself.
// The Metrics tab's differences keep the precision of the values they compare: a count whole,
// a time in tenths, a distance in hundredths; text that is no number is "changed" or blank.
TEST(GuiPin, DifferencesKeepThePrecisionOfTheirValues) {
  render::MetricTable now, a;
  now.columns = a.columns = {"DMDP"};
  auto row = [](const char* name, const char* v) { return render::MetricTable::Row{name, {v}}; };
  now.rows = {row("fallbacks", "182"), row("merge time [s]", "11.4"), row("gap [m]", "24.10 / 1.5"),
              row("front", "v2"), row("same", "v1")};
  a.rows = {row("fallbacks", "0"), row("merge time [s]", "10.9"), row("gap [m]", "30.00 / 2.0"),
            row("front", "v1"), row("same", "v1")};
  const render::MetricTable t = gui::compared_metrics(now, a);
  ASSERT_EQ(t.rows.size(), 5u);
  const std::vector<std::string> deltas = {"+182", "+0.5", "-5.90", "changed", ""};
  for (std::size_t i = 0; i < deltas.size(); ++i) {
    ASSERT_EQ(t.rows[i].values.size(), 3u);  // now, A, the difference
    EXPECT_EQ(t.rows[i].values[2], deltas[i]) << t.rows[i].name;
  }
}

TEST(GuiPin, AnotherFileIsPinnedAsAWithItsOwnRun) {
  const std::string dir = temp_dir("compare");
  scenario::Scenario other = light_scenario();
  other.ego.v_mps = 16;
  other.name = "other";
  scenario::save_scenario(other, dir + "/other.json");
  write_text(dir + "/broken.json", "{\"name\": ");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item menu:File\nwait 2\nclick_item \"Compare with file...\"\nwait 2\n"
                           "assert_state modal == \"Compare with scenario\"\n"
                           "key escape\nwait 2\n"
                           "compare " + dir + "/broken.json\nwait 2\n"
                           "assert_state modal == \"Error\"\n"
                           "assert_state error contains \"broken.json\"\n"
                           "key escape\nwait 2\n"
                           "assert_state pinned == false\n"
                           "compare " + dir + "/other.json\nwait_idle 300\n"
                           "assert_state pinned == true\n"
                           "assert_state pinned_source == \"other.json\"\n"
                           "assert_state undo == 0\n"
                           "assert_model /ego/v_mps == 20\n";
  std::vector<double> a_t, a_l;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              a_t = app.pin.a.egos.at(0).t_s;
              a_l = app.pin.a.egos.at(0).l_m;
            }),
            0);
  const sim::Run run = study::run_planner(other, study::planner_of(other));  // A's DMDP run
  ASSERT_EQ(a_t.size(), run.steps.size());
  for (std::size_t i = 0; i < a_t.size(); ++i) {
    EXPECT_DOUBLE_EQ(a_t[i], run.steps[i].t_s);
    EXPECT_DOUBLE_EQ(a_l[i], run.steps[i].l_m);
  }
  fs::remove_all(dir);
}

// Side by side: A's figure in a pane of its own left of the current one, both on the same axes
// and plot areas (ranges that hold both results' data), a drag on A's pane edits nothing, its
// readout names A's egos, the same drag on the current pane moves the vehicle, and Export PNG
// writes both panes.
TEST(GuiPin, SideBySidePanesShareTheirAxesAndOnlyTheCurrentOneEdits) {
  const std::string dir = temp_dir("sidebyside");
  scenario::Scenario other = light_scenario();
  other.ego.v_mps = 12;  // slower than anything in the open file
  other.name = "other";
  scenario::save_scenario(other, dir + "/other.json");
  // light.json: v3 starts at -110 m at 22.22 m/s: at t = 5 s it is at 1.1 m (in both files).
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "compare " + dir + "/other.json\nwait_idle 300\n"
                           "click_item \"Side by side\"\nwait 3\n"
                           "drag_data figure:position:A 5 1.1 5 31.1 10\nwait 2\n"
                           "assert_state undo == 0\n"
                           "hover_data figure:position:A 5 100\nwait 2\n"
                           "assert_state hover contains \"A: DMDP at t = \"\n"
                           "drag_data figure:position 5 1.1 5 31.1 10\nwait 2\n"
                           "assert_state undo == 1\n"
                           "assert_model /vehicles/2/l_m > -100\n"
                           "key ctrl+z\nwait_idle 300\n"
                           "click_item \"tab:Velocity\"\nwait 3\n"
                           "click_item \"Export PNG, SVG + CSV\"\nwait 3\n"
                           "assert_state status contains \"paper_scenario2_velocity.png\"\n";
  render::AxisMap pane_a, pane_now;
  gui::AppState::Rect both{};
  double v_lo = 1e9, v_hi = -1e9;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              pane_a = app.plots.at("figure:velocity:A");
              pane_now = app.plots.at("figure:velocity");
              both = app.items.at("figure:velocity:panes");
              for (const render::FigureData* d : {&app.pin.a, &app.result->figures})
                for (const auto& e : d->egos)
                  for (double v : e.v_mps) v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
            }),
            0);
  EXPECT_LT(pane_a.max.x, pane_now.min.x);  // A on the left
  EXPECT_EQ(pane_a.x.lo, pane_now.x.lo);    // the same axes...
  EXPECT_EQ(pane_a.x.hi, pane_now.x.hi);
  EXPECT_EQ(pane_a.y.lo, pane_now.y.lo);
  EXPECT_EQ(pane_a.y.hi, pane_now.y.hi);
  EXPECT_FLOAT_EQ(pane_a.min.y, pane_now.min.y);  // ...on plot areas of the same size
  EXPECT_FLOAT_EQ(pane_a.max.y, pane_now.max.y);
  EXPECT_NEAR(pane_a.max.x - pane_a.min.x, pane_now.max.x - pane_now.min.x, 1.0f);
  EXPECT_LE(pane_a.y.lo, v_lo);  // holding both results (A's ego is the slowest)
  EXPECT_GE(pane_a.y.hi, v_hi);
  EXPECT_LT(v_lo, 12.5);
  render::Image png;
  std::string err;
  ASSERT_TRUE(render::read_png(dir + "/paper_scenario2_velocity.png", &png, &err)) << err;
  EXPECT_NEAR(png.width, both.max.x - both.min.x, 1.0);  // both panes
  EXPECT_GT(png.width, 2 * (pane_now.max.x - pane_now.min.x));
  // The SVG draws both panes too: as wide, each with its title and its playback line (t = 0 s,
  // 2 px wide).
  const std::string svg = read_text(dir + "/paper_scenario2_velocity.svg");
  char size[64];
  std::snprintf(size, sizeof size, "width=\"%g\"", std::round(both.max.x - both.min.x));
  EXPECT_NE(svg.find(size), std::string::npos) << size;
  EXPECT_NE(svg.find(">A: other.json</text>"), std::string::npos);
  EXPECT_NE(svg.find(">Current: "), std::string::npos);
  std::size_t titles = 0;  // one a pane (the unseen layouts draw none)
  for (std::size_t at = svg.find(">Velocity over time"); at != std::string::npos;
       at = svg.find(">Velocity over time", at + 1))
    ++titles;
  EXPECT_EQ(titles, 2u);
  const std::string playback = "fill=\"#009e73\" fill-opacity=\"0.784\"";
  std::vector<double> line_x;
  for (std::size_t at = svg.find(playback); at != std::string::npos; at = svg.find(playback, at + 1))
    line_x.push_back(std::atof(svg.c_str() + svg.find(" d=\"M", at) + 5));
  ASSERT_EQ(line_x.size(), 2u);
  EXPECT_NEAR(line_x[0], pane_a.to_pixel(0, 0).x - both.min.x, 1.6);  // a 2 px line's edge
  EXPECT_NEAR(line_x[1], pane_now.to_pixel(0, 0).x - both.min.x, 1.6);
  fs::remove_all(dir);
}

// A pinned run's ghosts make the position-time legend long (11 entries here, 12 with an unsafe
// step of A): at 1600x900 the plot area still keeps most of its figure's width in the tab, side
// by side (at UI scale 1 and 1.5) and in presentation mode: the legend goes below the plot, in
// columns. (It took 70 % of a side-by-side pane's width beside the plot.)
TEST(GuiPin, APinnedRunsLongLegendLeavesThePlotItsShare) {
  const std::string dir = temp_dir("pinlegend");
  auto keeps = [](const std::string& pane, const char* height) {
    return "assert_state plot_width_share:" + pane + " >= 0.6\n"
           "assert_state plot_height_share:" + pane + " >= " + height + "\n";
  };
  write_text(dir + "/t.script",
             "open " + write_light(dir) + "\nwait_idle 300\n"
             "click_item \"Pin as A\"\nwait 1\nset /ego/l_m 60\nwait_idle 300\nwait 2\n" +
             keeps("figure:position", "0.45") + "click_item \"Side by side\"\nwait 3\n" +
             keeps("figure:position:A", "0.45") + keeps("figure:position", "0.45") +
             // (the panes are some 250 px high under the banner's three lines at UI scale 1.5:
             // title and axes take half of it)
             "ui_scale 1.5\nwait 3\n" +
             keeps("figure:position:A", "0.27") + keeps("figure:position", "0.27") +
             "ui_scale 1\nclick_item \"Side by side\"\nwait 2\npresentation on\nwait 3\n" +
             keeps("presentation:position", "0.5"));
  merge::gui::GuiOptions o = script_options(dir + "/t.script", dir + "/state");
  o.width = 1600;
  o.height = 900;
  EXPECT_EQ(merge::gui::run_offscreen(o), 0);
  fs::remove_all(dir);
}
