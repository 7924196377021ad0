// Direct manipulation in the position-time and velocity figures with the mouse: a click on a
// vehicle's line selects it, a drag changes its initial position or speed by the vertical motion
// (one undo step), a drag away from the lines pans the view and edits nothing.
#include <gtest/gtest.h>

#include <filesystem>

#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge_test;

TEST(GuiFigureEdit, ClickSelectsDragMovesAndElsewherePans) {
  const std::string dir = temp_dir("figedit");
  // light.json: v1 starts at 50 m, v3 at -110 m, both at 22.22 m/s: at t = 5 s they are at
  // 161.1 m and 1.1 m.
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_data figure:position 5 161.1\nwait 2\n"
                           "assert_state selected_vehicle == 0\n"
                           "assert_state undo == 0\n"
                           "drag_data figure:position 5 1.1 5 31.1 10\nwait 2\n"
                           "assert_state selected_vehicle == 2\n"
                           "assert_state undo == 1\n"
                           // up by the drag: 30 m on the axis at the press, to a pixel (the
                           // mouse is at whole pixels; one is 2.7 m here) and 0.5 m steps
                           "assert_model /vehicles/2/l_m > -83.5\n"
                           "assert_model /vehicles/2/l_m < -76.5\n"
                           "key ctrl+z\n"
                           "assert_model /vehicles/2/l_m == -110\n"
                           "drag_data figure:position 16 -60 16 -30 10\nwait 2\n"  // no line there
                           "assert_state undo == 0\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

// The drag goes on where the mouse leaves the figure: v2's line at t = 8 s (26.39 m/s) dragged
// to 38 m/s, above the axis's top, sets 38 m/s (137 km/h = 38.06 m/s in the UI's whole km/h).
TEST(GuiFigureEdit, ADragCarriedOutOfTheFigureFollowsTheMouse) {
  const std::string dir = temp_dir("figout");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item tab:Velocity\nwait 3\n"
                           "assert_state plot_y_max:figure:velocity < 37\n"
                           "drag_data figure:velocity 8 26.39 8 38 10\nwait 2\n"
                           "assert_state undo == 1\n"
                           "assert_model /vehicles/1/behaviour/changes/0/v_mps > 37.4\n"
                           "assert_model /vehicles/1/behaviour/changes/0/v_mps < 38.6\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiFigureEdit, DraggingAVehiclesVelocityLineChangesTheSpeedThatGovernsIt) {
  const std::string dir = temp_dir("figspeed");
  // light.json: v2 starts at 22.22 m/s and, by its scripted change from t = 1 s, holds 26.39 m/s
  // from t = 3.8 s on; v1 and v3 keep 22.22 m/s. Dragged up by 2 m/s at t = 8 s, v2's change
  // targets 28.39 m/s, in whole km/h (the UI's unit) 102 km/h = 28.33 m/s; its start speed stays.
  // At t = 5 s v1's and v3's lines coincide: the one drawn last, on top, is taken (v3); its
  // initial speed, 24.22 m/s -> 87 km/h = 24.17 m/s.
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item tab:Velocity\nwait 3\n"
                           "click_data figure:velocity 8 26.39\nwait 2\n"
                           "assert_state selected_vehicle == 1\n"
                           "assert_state undo == 0\n"
                           "drag_data figure:velocity 8 26.39 8 28.39 10\nwait 2\n"
                           "assert_state undo == 1\n"
                           "assert_model /vehicles/1/behaviour/changes/0/v_mps > 27.8\n"
                           "assert_model /vehicles/1/behaviour/changes/0/v_mps < 28.9\n"
                           "assert_model /vehicles/1/v_mps ~ 22.2222222 1e-6\n"
                           "key ctrl+z\n"
                           "assert_model /vehicles/1/behaviour/changes/0/v_mps ~ 26.3888889 1e-6\n"
                           "wait_idle 300\n"
                           "drag_data figure:velocity 5 22.22 5 24.22 10\nwait 2\n"
                           "assert_state selected_vehicle == 2\n"
                           "assert_model /vehicles/2/v_mps > 23.6\n"
                           "assert_model /vehicles/2/v_mps < 24.8\n"
                           "assert_model /vehicles/0/v_mps ~ 22.2222222 1e-6\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}
