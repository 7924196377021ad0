// Direct manipulation in the bird's-eye view with the mouse: a click selects a vehicle without
// moving it, a drag moves it by the mouse's motion (one undo step), Ctrl+wheel changes its speed
// by one unit of the UI's speed unit a notch.
#include <gtest/gtest.h>

#include <filesystem>

#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

TEST(GuiBirdseyeEdit, ClickSelectsAndDragMovesOneUndoStep) {
  const std::string dir = temp_dir("birdseye");
  // light.json: v1 at 50 m, v2 at -30 m, v3 at -110 m, all 80 km/h.
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item car:v3\nwait 2\n"
                           "assert_state selected_vehicle == 2\n"
                           "assert_model /vehicles/2/l_m == -110\n"
                           "assert_state undo == 0\n"
                           "drag_item car:v2 60 0 10\nwait 2\n"
                           "assert_state selected_vehicle == 1\n"
                           "assert_state undo == 1\n"
                           "assert_model /vehicles/1/l_m > -30\n"
                           "key ctrl+z\n"
                           "assert_model /vehicles/1/l_m == -30\n"
                           "key ctrl+y\n";
  double l = 0, px_per_m = 0;
  ASSERT_EQ(run_script_text(dir, body, [&](gui::AppState& app) {
              l = app.doc.scenario.vehicles.at(1).l_m;
              px_per_m = app.birdseye.px_per_m;
            }),
            0);
  EXPECT_NEAR(l, -30 + 60 / px_per_m, 0.6);  // 60 px at the view's scale, in 0.5 m steps
  fs::remove_all(dir);
}

TEST(GuiBirdseyeEdit, CtrlWheelChangesTheSpeedInTheUisUnit) {
  const std::string dir = temp_dir("birdwheel");
  // light.json: v3 at 80 km/h (22.22 m/s). Two notches up in km/h: 82 km/h; then in m/s (the
  // View menu's unit), one notch down from 22.78 m/s: 21.78 m/s (one unit off the speed as it
  // was, not snapped to whole m/s), and one up again: 22.78 m/s. A wheel without Ctrl changes
  // nothing of the vehicle.
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "scroll_item car:v3 1 ctrl\nwait 2\nscroll_item car:v3 1 ctrl\nwait 2\n"
                           "assert_state selected_vehicle == 2\n"
                           "assert_model /vehicles/2/v_mps ~ 22.7777778 1e-6\n"
                           "scroll_item car:v3 1\nwait 2\n"
                           "assert_model /vehicles/2/v_mps ~ 22.7777778 1e-6\n"
                           "click_item menu:View\nwait 2\nclick_item \"Speeds in m/s\"\nwait 2\n"
                           "scroll_item car:v3 -1 ctrl\nwait 2\n"
                           "assert_model /vehicles/2/v_mps ~ 21.7777778 1e-6\n"
                           "scroll_item car:v3 1 ctrl\nwait 2\n"
                           "assert_model /vehicles/2/v_mps ~ 22.7777778 1e-6\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

// While a drag holds a vehicle, the outline that follows the mouse stays where the edited
// scenario puts the vehicle: the original box moved by the mouse's motion. It stays there once
// the view shows a plan of the dragged value, whose box is already at the new place (the
// outline had been offset by the motion a second time then). And a drag held still gets the
// whole job of its value while the mouse is down (it had been given first plans only, again
// and again, until the release).
TEST(GuiBirdseyeEdit, TheDragOutlineStaysUnderTheMouseOnceTheDraggedPlanIsShown) {
  const std::string dir = temp_dir("birddrag");
  const std::string light = write_light(dir);
  gui::AppState::Rect box;  // v2's box before the drag
  double px_per_m = 0;
  ASSERT_EQ(run_script_text(dir, "open " + light + "\nwait_idle 300\nwait 2\n", [&](gui::AppState& app) {
              box = app.items.at("car:v2");
              px_per_m = app.birdseye.px_per_m;
            }),
            0);
  const int x = static_cast<int>((box.min.x + box.max.x) / 2), y = static_cast<int>((box.min.y + box.max.y) / 2);
  const int dx = 60;
  std::string body = "open " + light + "\nwait_idle 300\nwait 2\nmove " + std::to_string(x) + " " +
                     std::to_string(y) + "\ndown\nwait 2\n";
  for (int s = 1; s <= 6; ++s) body += "move " + std::to_string(x + s * dx / 6) + " " + std::to_string(y) + "\nwait 1\n";
  // Held still, the drag's value gets its whole job: complete before the mouse is released.
  body += "mark held\nwait_idle 300\nwait 3\nassert_state results == 2\nmark\nup\nwait_idle 300\n";
  const std::string script = dir + "/drag.script";
  write_text(script, body);
  int outlined = 0, moved_box = 0;
  float worst_px = 0;
  const int rc = gui::run_offscreen(script_options(script, dir + "/state"), {}, [&](gui::AppState& app) {
    if (app.script_mark != "held") return;
    const auto o = app.items.find("drag:v2");
    if (o == app.items.end() || o->second.frame != app.frame) return;
    ++outlined;
    worst_px = std::max(worst_px, std::abs(o->second.max.x - (box.max.x + dx)));
    const auto c = app.items.find("car:v2");
    if (c != app.items.end() && std::abs(c->second.max.x - (box.max.x + dx)) < 0.5 * px_per_m + 1) ++moved_box;
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GT(outlined, 10);
  EXPECT_GT(moved_box, 0) << "the view never showed a plan of the dragged value while held";
  EXPECT_LE(worst_px, 0.5 * px_per_m + 1) << "0.5 m steps";
  fs::remove_all(dir);
}
