// Small UI faults, each reproduced through the real UI offscreen: Escape closes the file dialog,
// the value map's readout gives V under the cursor, saving keeps the file's layout.
#include <gtest/gtest.h>

#include <filesystem>

#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge_test;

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
  EXPECT_EQ(run_script_text(dir, body), 0);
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
