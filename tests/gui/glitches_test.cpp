// Small UI faults, each reproduced through the real UI offscreen: Escape closes the file dialog,
// the value map's readout gives V under the cursor, saving keeps the file's layout, the figures'
// speeds follow the UI's unit, the file list is opaque, the speed-limit canvas keeps clear of
// the scrollbars, cars are landscape, the bird's-eye overlays leave the road's labels free at
// every UI scale, the signs of a step in the speed limit sit side by side, and the figures hold
// still while an edit's results stream in.
#include <gtest/gtest.h>
#include <imgui_internal.h>

#include <filesystem>

#include "render/image.hpp"
#include "script_fixture.hpp"
#include "ui_internal.hpp"

namespace fs = std::filesystem;
using namespace merge_test;

namespace {

using Rect = merge::gui::AppState::Rect;

bool overlap(const Rect& a, const Rect& b) {
  return a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y;
}

// The ImGui window whose name contains `part` (a child's name holds its parent's), or nullptr.
ImGuiWindow* window_named(const char* part) {
  for (ImGuiWindow* w : GImGui->Windows)
    if (std::string(w->Name).find(part) != std::string::npos && w->WasActive) return w;
  return nullptr;
}

}  // namespace

TEST(GuiGlitches, EscapeClosesTheFileDialog) {
  const std::string dir = temp_dir("escape");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "key ctrl+o\nwait 2\n"
                           "assert_state modal == \"Open scenario\"\n"
                           "key escape\nwait 2\n"
                           "assert_state modal == \"\"\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiGlitches, ValueMapReadoutShowsTheValueUnderTheCursor) {
  const std::string dir = temp_dir("valuehover");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item \"tab:Value map\"\nwait 2\n"
                           "wait_idle 60\n"  // the map is computed once its tab is shown
                           "hover_data figure:value-map 0 0\nwait 2\n"  // the plan's start
                           "assert_state hover contains \"V = \"\n";
  std::string hover;
  double v0 = merge::render::kNaN;  // at t = 0 only the initial state is reachable
  EXPECT_EQ(run_script_text(dir, body, [&](merge::gui::AppState& app) {
              hover = app.hover_text;
              for (const auto& c : app.result->figures.value_map.cells)
                if (c.t_s == 0) v0 = c.value;
            }),
            0);
  char want[64];
  std::snprintf(want, sizeof want, "V = %.4g (", v0);
  EXPECT_NE(hover.find(want), std::string::npos) << hover << " / " << want;
  fs::remove_all(dir);
}

TEST(GuiGlitches, SavingKeepsTheFilesKeyOrderAndOmittedFields) {
  const std::string dir = temp_dir("layout");
  const std::string scn = dir + "/mine.json";
  // A file as a user writes it: few fields, horizon in seconds, its own key order.
  write_text(scn, R"({
  "name": "mine",
  "version": 2,
  "description": "Written by hand.",
  "ego": {"v_mps": 20, "l_m": 0},
  "road": {"merge_start_m": 200, "merge_by_m": 250, "lane_end_m": 550, "target_lane_speed_limit_mps": 27.78},
  "speed_limit": [{"l_m": 0, "v_mps": 27.78}],
  "vehicles": [{"id": "v1", "l_m": 50, "v_mps": 22}],
  "planner": {"lattice": {"horizon_s": 5, "dt_s": 0.5}}
}
)");
  const std::string body = "open " + scn + "\nwait 2\n"
                           "set /ego/v_mps 21\n"
                           "save\nwait 1\n"
                           "assert_file " + scn + " /ego/v_mps == 21\n";
  ASSERT_EQ(run_script_text(dir, body), 0);
  const std::string saved = read_text(scn);
  EXPECT_LT(saved.find("\"name\""), saved.find("\"version\""));  // the file's order
  EXPECT_LT(saved.find("\"v_mps\": 21"), saved.find("\"l_m\": 0"));
  EXPECT_NE(saved.find("\"horizon_s\": 5"), std::string::npos);
  EXPECT_EQ(saved.find("horizon_steps"), std::string::npos);
  EXPECT_EQ(saved.find("\"idm\""), std::string::npos);  // left out, still left out
  fs::remove_all(dir);
}

// Presentation mode: the position figure's legend no longer takes ~40 % of the plot (it goes
// below it), and the playback bar's last control ends inside the window.
TEST(GuiGlitches, PresentationKeepsThePlotWideAndTheBarInside) {
  const std::string dir = temp_dir("presentation");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "presentation on\nwait 3\n";
  merge::gui::AppState::Rect fig{}, view{};
  merge::render::AxisMap plot;
  float width = 0;
  ASSERT_EQ(run_script_text(dir, body, [&](merge::gui::AppState& app) {
              fig = app.items["presentation:position"];
              view = app.items["View length"];
              plot = app.plots["presentation:position"];
              width = ImGui::GetIO().DisplaySize.x;
            }),
            0);
  EXPECT_GT(plot.max.x - plot.min.x, 0.75f * (fig.max.x - fig.min.x));
  EXPECT_LE(view.max.x, width);
  fs::remove_all(dir);
}

TEST(GuiGlitches, FigureReadoutsFollowTheUisSpeedUnit) {
  const std::string dir = temp_dir("unit");
  // Hovering 26.5 m/s = 95.4 km/h (the readout is of the pixel: within 0.2 km/h).
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item tab:Velocity\nwait 3\n"
                           "hover_data figure:velocity 8 26.5\nwait 2\n"
                           "assert_state hover contains \"y = 95.\"\n"
                           "assert_state hover contains \" km/h, a = \"\n"  // the egos' speeds
                           "click_item menu:View\nwait 2\nclick_item \"Speeds in m/s\"\nwait 2\n"
                           "hover_data figure:velocity 8 26.5\nwait 2\n"
                           "assert_state hover contains \"y = 26.\"\n"
                           "assert_state hover contains \" m/s, a = \"\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

// The open dialog's file list over the figures: its empty lower part is one opaque colour.
TEST(GuiGlitches, TheFileListIsOpaque) {
  const std::string dir = temp_dir("opaque");
  const std::string shot = dir + "/dialog.png";
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "key ctrl+o\nwait 3\nscreenshot " + shot + "\n";
  Rect list{};
  ASSERT_EQ(run_script_text(dir, body, [&](merge::gui::AppState& app) { list = app.items["file_list"]; }), 0);
  merge::render::Image img;
  std::string err;
  ASSERT_TRUE(merge::render::read_png(shot, &img, &err)) << err;
  const int x0 = static_cast<int>(list.min.x) + 4, x1 = static_cast<int>(list.max.x) - 4;
  const int y1 = static_cast<int>(list.max.y) - 4, y0 = y1 - static_cast<int>((list.max.y - list.min.y) / 4);
  ASSERT_GT(x1 - x0, 100);
  ASSERT_GT(y1 - y0, 20);
  const merge::render::Rgba bg = img.at(x0, y0);
  int other = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) other += merge::render::colour_distance(img.at(x, y), bg) > 0;
  EXPECT_EQ(other, 0);
  fs::remove_all(dir);
}

// The speed-limit canvas fits its panel: no horizontal scrollbar, nothing under the vertical one.
TEST(GuiGlitches, SpeedLimitCanvasKeepsClearOfTheScrollbars) {
  for (const char* scale : {"1", "1.5"}) {
    const std::string dir = temp_dir("canvas");
    const std::string body = "open " + write_light(dir) + "\nui_scale " + scale + "\nwait 3\n"
                             "click_item \"tab:Speed limit\"\nwait 5\n";
    bool found = false, scrollbar_x = true;
    float canvas_right = 0, inner_right = 0;
    ASSERT_EQ(run_script_text(dir, body, [&](merge::gui::AppState& app) {
                const ImGuiWindow* w = window_named("##sl");
                found = w != nullptr;
                if (!found) return;
                scrollbar_x = w->ScrollbarX;
                inner_right = w->InnerClipRect.Max.x;
                canvas_right = app.items["speed_limit_canvas"].max.x;
              }),
              0);
    ASSERT_TRUE(found) << scale;
    EXPECT_FALSE(scrollbar_x) << scale;
    EXPECT_LE(canvas_right, inner_right + 0.5f) << scale;
    fs::remove_all(dir);
  }
}

// At UI scales 1 and 1.5 (1600x900), in the editor and in presentation mode, and at 1.5 with an
// unsafe run (whose readout says so in presentation mode): every car is wider than tall, and the
// readout and the zone legend cover neither each other nor the vehicles' labels, the markers and
// the ruler; the speed-limit sign is there, clear of the ruler and of the egos' labels.
TEST(GuiGlitches, BirdseyeCarsAreLandscapeAndOverlaysLeaveTheLabelsFree) {
  // light.json with the ego 60 m further: the IDM ego enters a prohibited zone
  const std::string unsafe = "set /ego/l_m 60\nwait_idle 300\n";
  for (const char* scale : {"1", "1.5"}) {
    for (const char* mode : {"", "presentation on\nwait 3\n"}) {
      for (const char* t : {"0", "6", "0 unsafe"}) {  // at 0 s the ramp is at its lowest
        const bool is_unsafe = std::string(t) == "0 unsafe";
        if (is_unsafe && std::string(scale) == "1") continue;  // it covered the lanes at 1.5 only
        const std::string dir = temp_dir("overlays");
        write_text(dir + "/t.script", "open " + write_light(dir) + "\nwait_idle 300\n" +
                                          (is_unsafe ? unsafe : "") + "ui_scale " + scale +
                                          "\nwait 3\n" + mode + "seek " + (is_unsafe ? "0" : t) +
                                          "\nwait 3\n");
        merge::gui::GuiOptions o = script_options(dir + "/t.script", dir + "/state");
        o.width = 1600;
        o.height = 900;
        std::vector<merge::gui::BirdseyeState::Car> cars;
        std::map<std::string, Rect> r;
        bool any_unsafe = false;
        ASSERT_EQ(merge::gui::run_offscreen(o, [&](merge::gui::AppState& app) {
                    cars = app.birdseye.cars;
                    if (app.result)
                      for (const auto& e : app.result->figures.egos) any_unsafe |= !e.safety_note.empty();
                    for (const auto& [k, v] : app.items)
                      if (k.rfind("birdseye:", 0) == 0 && v.frame == app.frame) r[k] = v;
                  }),
                  0);
        const std::string what = std::string("scale ") + scale + (*mode ? ", presentation" : "") + ", t = " + t;
        ASSERT_EQ(any_unsafe, is_unsafe) << what;
        ASSERT_FALSE(cars.empty()) << what;
        for (const auto& c : cars) EXPECT_GT(c.max.x - c.min.x, c.max.y - c.min.y) << what << " " << c.id;
        std::vector<std::string> covered = {"birdseye:markers", "birdseye:ruler"};
        for (const auto& c : cars) covered.push_back("birdseye:label:" + c.id);
        for (const auto& k : covered) ASSERT_TRUE(r.count(k)) << what << " " << k;
        for (const char* k : {"birdseye:readout", "birdseye:legend"}) ASSERT_TRUE(r.count(k)) << what << " " << k;
        EXPECT_FALSE(overlap(r["birdseye:readout"], r["birdseye:legend"])) << what;
        for (const char* o2 : {"birdseye:readout", "birdseye:legend"})
          for (const auto& l : covered) EXPECT_FALSE(overlap(r[o2], r[l])) << what << ": " << o2 << " over " << l;
        // the speed-limit sign (light.json's one point, at 0 m, in view), clear of the ruler: the
        // view grows with the UI scale so that it has room for it
        ASSERT_TRUE(r.count("birdseye:sign:0")) << what;
        EXPECT_FALSE(overlap(r["birdseye:sign:0"], r["birdseye:ruler"])) << what;
        for (const char* k : {"birdseye:ego_label:0", "birdseye:ego_label:1"}) {  // DMDP, IDM
          ASSERT_TRUE(r.count(k)) << what << " " << k;
          EXPECT_FALSE(overlap(r[k], r["birdseye:ruler"])) << what << ": " << k << " over the ruler";
          EXPECT_FALSE(overlap(r[k], r["birdseye:sign:0"])) << what << ": " << k << " over the sign";
        }
        EXPECT_FALSE(overlap(r["birdseye:ego_label:0"], r["birdseye:ego_label:1"])) << what;
        // the markers' labels apart, whole, off the egos' and above the ruler (merge start and
        // merge-by are 50 m apart)
        std::vector<std::string> markers;
        for (const auto& [k, v] : r)
          if (k.rfind("birdseye:marker_label:", 0) == 0) markers.push_back(k);
        if (std::string(t) == "6") {  // both lines in view: both labels fit at scale 1
          ASSERT_GE(markers.size(), 1u) << what;
          if (std::string(scale) == "1") {
            EXPECT_EQ(markers.size(), 2u) << what;
          }
        }
        for (std::size_t i = 0; i < markers.size(); ++i) {
          EXPECT_GE(r[markers[i]].min.x, r["birdseye:markers"].min.x) << what << " " << markers[i];
          EXPECT_LE(r[markers[i]].max.x, r["birdseye:markers"].max.x) << what << " " << markers[i];
          EXPECT_LE(r[markers[i]].max.y, r["birdseye:ruler"].min.y) << what << " " << markers[i];
          EXPECT_LE(r[markers[i]].max.y, r["birdseye:markers"].max.y + 0.01f) << what << " " << markers[i];
          for (const char* e : {"birdseye:ego_label:0", "birdseye:ego_label:1"})
            EXPECT_FALSE(overlap(r[markers[i]], r[e])) << what << ": " << markers[i] << " over " << e;
          for (std::size_t j = i + 1; j < markers.size(); ++j)
            EXPECT_FALSE(overlap(r[markers[i]], r[markers[j]])) << what << ": " << markers[i] << " over " << markers[j];
        }
        fs::remove_all(dir);
      }
    }
  }
}

// While an edit is planned, the bird's-eye view's badge ("simulating...") covers neither the
// readout, the zone legend, nor the vehicles' labels, at UI scales 1 and 1.5.
TEST(GuiGlitches, TheBirdseyeBadgeLeavesTheLegendAndLabelsFree) {
  for (const char* scale : {"1", "1.5"}) {
    const std::string dir = temp_dir("badge");
    // the script ends two frames after the edit: its closed loops are still running
    write_text(dir + "/t.script", "open " + write_light(dir) + "\nwait_idle 300\nui_scale " + scale +
                                      "\nwait 3\nset /ego/v_mps 21\nwait 2\n");
    merge::gui::GuiOptions o = script_options(dir + "/t.script", dir + "/state");
    o.width = 1600;
    o.height = 900;
    std::map<std::string, Rect> r;
    std::vector<merge::gui::BirdseyeState::Car> cars;
    ASSERT_EQ(merge::gui::run_offscreen(o, [&](merge::gui::AppState& app) {
                cars = app.birdseye.cars;
                for (const auto& [k, v] : app.items)
                  if (k.rfind("birdseye:", 0) == 0 && v.frame == app.frame) r[k] = v;
              }),
              0);
    ASSERT_TRUE(r.count("birdseye:badge")) << scale << ": no badge while planning";
    std::vector<std::string> free = {"birdseye:readout", "birdseye:legend"};
    for (const auto& c : cars) free.push_back("birdseye:label:" + c.id);
    for (const auto& k : free) {
      ASSERT_TRUE(r.count(k)) << scale << " " << k;
      EXPECT_FALSE(overlap(r["birdseye:badge"], r[k])) << scale << ": the badge over " << k;
    }
    fs::remove_all(dir);
  }
}

// The outcome banner above the figures keeps the height it had at this width whatever it says
// ("simulating", a line a planner, "previous edit"): the figures do not move up while an edit's
// results stream in (they moved by a line or two with every edit).
class GuiHoldStill : public ::testing::TestWithParam<bool> {};

// light.json (one line a planner) and paper scenario 2 (its DMDP line wraps at 1280 px)
TEST_P(GuiHoldStill, TheFiguresHoldStillWhileAnEditsResultsStreamIn) {
  const std::string dir = temp_dir("holdstill");
  std::string file = dir + "/paper_scenario2.json";
  if (GetParam()) merge::scenario::save_scenario(merge::scenario::load_scenario(
                        std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario2.json"), file);
  else file = write_light(dir);
  const std::string open = "open " + file + "\nwait_idle 300\nwait 2\n";
  float top = -1;
  ASSERT_EQ(run_script_text(dir, open, [&](merge::gui::AppState& app) {
              top = app.plots.at("figure:position").min.y;
            }),
            0);
  ASSERT_GT(top, 0);
  // The banner never gives back room at one width (a longer outcome may take more, once).
  const std::string same = "assert_state plot_top:figure:position == " + std::to_string(top) + " 0.01\n";
  const std::string at = "assert_state plot_top:figure:position >= " + std::to_string(top - 0.01) + "\n";
  std::string body = open + same + type_into("Speed/input", "23") + "key enter\n";
  for (int frames : {1, 1, 2, 4, 8, 16}) body += "wait " + std::to_string(frames) + "\n" + at;
  body += "wait_idle 300\nwait 2\n" + at + "assert_state live_updates > 0\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(GuiGlitches, GuiHoldStill, ::testing::Values(false, true));

// A step in the ramp's limit is two points close together: each sign shows its own number
// (the second one covered the first), side by side, and a limit that is not whole keeps its
// decimal (86.5 km/h was signed "86").
TEST(GuiGlitches, TheSignsOfAStepInTheLimitSitSideBySide) {
  EXPECT_EQ(merge::gui::ui::speed_sign_text(80.0), "80");
  EXPECT_EQ(merge::gui::ui::speed_sign_text(86.5), "86.5");
  EXPECT_EQ(merge::gui::ui::speed_sign_text(24.0277777 * 3.6), "86.5");
  EXPECT_EQ(merge::gui::ui::speed_sign_text(79.96), "80");
  const std::string dir = temp_dir("signs");
  merge::scenario::Scenario s = light_scenario();
  s.speed_limit.points = {{0.0, 27.78}, {60.0, 27.78}, {60.5, 86.5 / 3.6}};
  merge::scenario::save_scenario(s, dir + "/step.json");
  std::map<std::string, Rect> r;
  ASSERT_EQ(run_script_text(dir, "open " + dir + "/step.json\nwait_idle 300\nwait 2\n",
                            [&](merge::gui::AppState& app) {
                              for (const auto& [k, v] : app.items)
                                if (k.rfind("birdseye:sign:", 0) == 0 && v.frame == app.frame) r[k] = v;
                            }),
            0);
  ASSERT_EQ(r.size(), 3u) << "every point's sign is drawn";
  for (const auto& [a, ra] : r)
    for (const auto& [b, rb] : r)
      if (a < b) {
        EXPECT_FALSE(overlap(ra, rb)) << a << " covers " << b;
      }
  EXPECT_LT(r["birdseye:sign:1"].max.x, r["birdseye:sign:2"].min.x);  // in the profile's order
  fs::remove_all(dir);
}

// The banner tells a run that kept clear of every prohibited zone but let the follower come
// within its RSS distance after the merge (the IDM baseline ahead of a fast follower): in the
// warning colour, with the shortfall; the DMDP run, which kept the distance, says nothing of it.
TEST(GuiGlitches, TheBannerTellsAFollowerWithinItsRssDistance) {
  const std::string dir = temp_dir("caution");
  merge::scenario::Scenario s =
      merge::scenario::load_scenario(std::string(MERGE_SOURCE_DIR) + "/scenarios/paper_scenario1.json");
  s.vehicles.at(1).l_m = -150;
  s.vehicles.at(1).v_mps = 28;
  s.planner.lattice.horizon_steps = 10;  // 5 s: cheaper plans, the same outcomes
  merge::scenario::save_scenario(s, dir + "/fast.json");
  std::map<std::string, std::string> banner;
  ASSERT_EQ(run_script_text(dir, "open " + dir + "/fast.json\nwait_idle 300\nwait 2\n",
                            [&](merge::gui::AppState& app) { banner = app.banner_text; }),
            0);
  ASSERT_EQ(banner.size(), 2u);
  for (const auto& [planner, text] : banner) {
    const bool idm = planner.find("IDM") != std::string::npos;
    EXPECT_EQ(text.find("UNSAFE"), std::string::npos) << text;
    EXPECT_EQ(text.find("caution: follower within its RSS distance (") != std::string::npos, idm)
        << text;
  }
  fs::remove_all(dir);
}

// A DMDP run that fails among vehicles changing speed says which ones and why (the prediction),
// and the Planner tab switches the prediction to bounded acceleration, one undo step, after
// which the same scenario merges safely (tests/data/sim: paper scenario 2, the ego at 97 km/h).
TEST(GuiGlitches, TheBannerNamesWhatThePredictionMissedAndThePlannerTabChangesIt) {
  const std::string dir = temp_dir("prediction");
  const std::string file =
      std::string(MERGE_SOURCE_DIR) + "/tests/data/sim/paper2_fast_ego_accelerating_hinderer.json";
  const std::string missed = "v2 changes speed, which the constant-speed prediction does not foresee";
  const std::string body = "open " + file + "\nwait_idle 600\nwait 2\n"
                           "assert_state banner:DMDP contains \"" + missed + "\"\n"
                           "assert_state banner:DMDP contains UNSAFE\n"
                           "click_item tab:Planner\nwait 2\n"
                           "click_item Prediction\nwait 2\n"
                           "click_item \"Prediction:bounded acceleration\"\nwait 2\n"
                           "assert_model /planner/prediction/type == \"bounded\"\n"
                           "assert_state undo == 1\n"
                           "wait_idle 600\nwait 2\n";
  std::map<std::string, std::string> banner;
  ASSERT_EQ(run_script_text(dir, body, [&](merge::gui::AppState& app) { banner = app.banner_text; }), 0);
  ASSERT_EQ(banner.count("DMDP"), 1u);
  EXPECT_EQ(banner["DMDP"].find("UNSAFE"), std::string::npos) << banner["DMDP"];
  EXPECT_EQ(banner["DMDP"].find("changes speed"), std::string::npos) << banner["DMDP"];
  EXPECT_EQ(banner["IDM"].find("changes speed"), std::string::npos) << banner["IDM"];
  fs::remove_all(dir);
}
