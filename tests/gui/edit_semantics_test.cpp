// Edit semantics of the editor, driven through the real UI offscreen with the mouse and the
// keyboard: typed values apply on Enter or focus loss as one undo step each, Ctrl+Z in an active
// field is the field's, a click on a speed-limit point selects it without moving it, a new dt
// keeps the horizon in seconds, errors name the on-screen field and outline it, the status bar
// tells the last edit, Save As never proposes the open file.
#include <gtest/gtest.h>

#include <filesystem>

#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;


TEST(GuiEditSemantics, TypedValueAppliesOnEnterAsOneUndoStep) {
  const std::string dir = temp_dir("typed");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "90") +  // km/h, the UI's unit
                           "assert_model /ego/v_mps == 20\n"  // still typing: not applied
                           "assert_state undo == 0\n"
                           "key enter\n"
                           "assert_model /ego/v_mps ~ 25 1e-9\n"
                           "assert_state undo == 1\n"
                           "key ctrl+z\n"  // after the commit, Ctrl+Z is the document's
                           "assert_model /ego/v_mps == 20\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, CtrlZInAnActiveFieldIsTheFieldsOwn) {
  const std::string dir = temp_dir("fieldundo");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "2") + "type 5\n"
                           "key ctrl+z\n"  // the field's own undo: the document is untouched
                           "assert_model /ego/v_mps == 20\n"
                           "assert_state undo == 0\n"
                           "key escape\n"  // drops the typing
                           "wait 2\n"
                           "assert_model /ego/v_mps == 20\n"
                           "assert_state undo == 0\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, TwoFieldsTypedOneAfterTheOtherAreTwoUndoSteps) {
  const std::string dir = temp_dir("twofields");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "90") +
                           type_into("Ego length [m]/input", "6") +  // the click commits speed
                           "key enter\n"
                           "assert_model /ego/v_mps ~ 25 1e-9\n"
                           "assert_model /ego/length_m == 6\n"
                           "assert_state undo == 2\n"
                           "key ctrl+z\n"
                           "assert_model /ego/length_m == 5\n"
                           "assert_model /ego/v_mps ~ 25 1e-9\n"
                           "key ctrl+z\n"
                           "assert_model /ego/v_mps == 20\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, ClickOnASpeedLimitPointSelectsWithoutMovingIt) {
  const std::string dir = temp_dir("click");
  // The only point is at (0 m, 100.008 km/h): press 2 m and 1 km/h off its centre (a few px).
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "click_item \"tab:Speed limit\"\nwait 2\n"
                           "click_data speed_limit 2 99\n"
                           "assert_state selected_point == 0\n"
                           "assert_model /speed_limit/0/l_m == 0\n"
                           "assert_model /speed_limit/0/v_mps == 27.78\n"
                           "assert_state undo == 0\n"
                           "drag_data speed_limit 2 99 3 98.5 4\n"  // within the click slop
                           "assert_model /speed_limit/0/v_mps == 27.78\n"
                           "drag_data speed_limit 2 99 2 59 8\n"  // a drag: moves by 40 km/h
                           "assert_model /speed_limit/0/v_mps ~ 16.67 0.15\n"
                           "assert_model /speed_limit/0/l_m == 0\n"
                           "assert_state undo == 1\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, NewTimeStepKeepsTheHorizonInSeconds) {
  const std::string dir = temp_dir("dt");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"  // 10 steps of 0.5 s
                           "click_item \"tab:Planner\"\nwait 2\n" +
                           type_into("Time step dt [s]/input", "0.25") + "key enter\n"
                           "assert_model /planner/lattice/dt_s == 0.25\n"
                           "assert_model /planner/lattice/horizon_steps == 20\n"
                           "assert_state undo == 1\n"
                           "key ctrl+z\n"
                           "assert_model /planner/lattice/horizon_steps == 10\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, ErrorNamesTheOnScreenFieldAndOutlinesIt) {
  const std::string dir = temp_dir("fielderror");
  const std::string shot = dir + "/error.png";
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "click_item vehicle:v2\nwait 1\n" +
                           type_into("Length [m]/input", "0") +  // must be > 0
                           "key enter\nwait 2\n"
                           "assert_state invalid == true\n"
                           "assert_state validation_error contains \"Vehicle v2 > Length [m]: must be > 0\"\n"
                           "assert_state error_field == \"Length [m]\"\n"
                           "assert_state selected_vehicle == 1\n"  // shown, so outlined
                           "screenshot " + shot + "\n";
  gui::AppState::Rect field{};
  const int rc = run_script_text(dir, body, [&](gui::AppState& app) {
    field = app.items["Length [m]"];
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GT(red_pixels_around(shot, field), 100);  // the outline around the field's row
  fs::remove_all(dir);
}

// The speed-limit table's cells are outlined like the other fields.
TEST(GuiEditSemantics, ErrorInTheSpeedLimitTableOutlinesItsCell) {
  const std::string dir = temp_dir("limiterror");
  const std::string shot = dir + "/error.png";
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "click_item \"tab:Speed limit\"\nwait 2\n"
                           "click_item \"Add point\"\nwait 2\n" +
                           type_into("point 1 l", "-5") +  // before point 0, at 0 m
                           "key enter\nwait 2\n"
                           "assert_state validation_error contains \"Speed limit table, point 1 l: "
                           "positions must be strictly increasing\"\n"
                           "assert_state error_field == \"point 1 l\"\n"
                           "screenshot " + shot + "\n";
  gui::AppState::Rect cell{}, other{};
  const int rc = run_script_text(dir, body, [&](gui::AppState& app) {
    cell = app.items["point 1 l"];
    other = app.items["point 1 v"];
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GT(red_pixels_around(shot, cell), 100);
  EXPECT_LT(red_pixels_around(shot, other), 20);  // the cell named, not the next one
  fs::remove_all(dir);
}

// The ego above the planner's speed cap: the cap by its label, both speeds in the UI's unit.
TEST(GuiEditSemantics, SpeedCapErrorInTheUisSpeedUnit) {
  const std::string dir = temp_dir("caperror");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "150") + "key enter\nwait 2\n"
                           "assert_state validation_error == \"Ego speed: must be <= Speed cap "
                           "(Planner tab) = 126 km/h, got 150 km/h (/ego/v_mps)\"\n"
                           "assert_state error_field == \"Ego speed\"\n"
                           "click_item menu:View\nwait 2\n"
                           "click_item \"Speeds in m/s\"\nwait 2\n"
                           "assert_state validation_error == \"Ego speed: must be <= Speed cap "
                           "(Planner tab) = 35 m/s, got 41.67 m/s (/ego/v_mps)\"\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, StatusBarTellsTheLastEditNotAnEarlierUndo) {
  const std::string dir = temp_dir("status");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "click_item \"Add vehicle\"\n"
                           "key ctrl+z\n"
                           "assert_state status == Undo\n"
                           "click_item \"Add vehicle\"\n"
                           "assert_state status contains \"Added vehicle v4\"\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, DuplicatedVehicleIsScrolledIntoView) {
  const std::string dir = temp_dir("duplicate");
  std::string body = "open " + write_light(dir) + "\nwait 2\n";
  for (int i = 0; i < 4; ++i) body += "click_item \"Add vehicle\"\nwait 1\n";  // 7 vehicles
  // The list shows about four rows: with the view at the top, v4 is the last row shown and
  // its duplicate goes just below the view unless the list scrolls to it.
  body += "scroll_item vehicle_list 30\nwait 2\nclick_item vehicle:v4\nwait 1\n"
          "click_item Duplicate\nwait 2\n"
          "assert_model /vehicles/4/id == v8\n";
  gui::AppState::Rect list{}, entry{};
  const int rc = run_script_text(dir, body, [&](gui::AppState& app) {
    list = app.items["vehicle_list"];
    entry = app.items["vehicle:v8"];
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GE(entry.min.y, list.min.y - 1);
  EXPECT_LE(entry.max.y, list.max.y + 1);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, SaveAsProposesANewFileNeverTheOpenOne) {
  const std::string dir = temp_dir("saveas");
  const std::string scn = write_light(dir);
  const std::string before = read_text(scn);
  const std::string body = "open " + scn + "\nwait 2\n"
                           "set /ego/v_mps 21\n"
                           "key ctrl+shift+s\nwait 2\n"
                           "assert_state modal == \"Save scenario as\"\n"
                           "assert_state path_input == \"" + dir + "/light-copy.json\"\n"
                           "key enter\nwait 2\n"
                           "assert_file " + dir + "/light-copy.json /ego/v_mps == 21\n"
                           "key ctrl+shift+s\nwait 2\n"
                           "assert_state path_input == \"" + dir + "/light-copy-copy.json\"\n"
                           "click_item \"Cancel##dlg\"\nwait 1\n";
  ASSERT_EQ(run_script_text(dir, body), 0);
  EXPECT_EQ(read_text(scn), before);  // the opened file was never touched
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, ATypedUnitIsReadNotDropped) {
  const std::string dir = temp_dir("typedunit");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "\"22 m/s\"") + "key enter\n"  // km/h UI
                           "assert_model /ego/v_mps ~ 22 1e-9\n" +
                           type_into("Ego speed/input", "abc") + "key enter\nwait 2\n"
                           "assert_model /ego/v_mps ~ 22 1e-9\n"  // refused, said so
                           "assert_state status contains \"Ego speed: \"\n"
                           "assert_state status contains \"is not a number\"\n"
                           "assert_state undo == 1\n" +
                           type_into("Ego length [m]/input", "\"5 ft\"") + "key enter\nwait 2\n"
                           "assert_model /ego/length_m == 5\n"
                           "assert_state status contains \"the unit here is m\"\n" +
                           type_into("Ego length [m]/input", "\"6 m\"") + "key enter\n"
                           "assert_model /ego/length_m == 6\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}

TEST(GuiEditSemantics, OneSpeedUnitForTheWholeUi) {
  const std::string dir = temp_dir("unit");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n" +
                           type_into("Ego speed/input", "72") + "key enter\n"  // km/h
                           "assert_model /ego/v_mps == 20\n"
                           "click_item menu:View\nwait 2\n"
                           "click_item \"Speeds in m/s\"\nwait 2\n" +
                           type_into("Ego speed/input", "25") + "key enter\n"  // now m/s
                           "assert_model /ego/v_mps == 25\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  // The choice is kept: the next start types in m/s too.
  const std::string again = "open " + write_light(dir) + "\nwait 2\n" +
                            type_into("Ego speed/input", "21") + "key enter\n"
                            "assert_model /ego/v_mps == 21\n";
  EXPECT_EQ(run_script_text(dir, again), 0);
  fs::remove_all(dir);
}

// The script runner clicks as a user does: an item scrolled out of its panel's view is not there
// to click (the click would land on whatever is drawn at its place), until the panel scrolls.
TEST(GuiScript, AnItemScrolledOutOfItsPanelIsNotClickedUntilItScrollsIntoView) {
  const std::string dir = temp_dir("scrolled");
  const std::string open = "open " + write_light(dir) + "\nwait 2\nclick_item vehicle:v1\nwait 1\n";
  ::testing::internal::CaptureStderr();
  const int hidden = run_script_text(dir, open + "click_item Behaviour\nwait 2\n");
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(hidden, 0);
  EXPECT_NE(err.find("item \"Behaviour\" is outside its panel's view"), std::string::npos) << err;
  EXPECT_EQ(run_script_text(dir, open + "scroll_item \"Vehicle label\" -20\nwait 2\n"
                                        "click_item Behaviour\nwait 2\n"
                                        "click_item \"Behaviour:scripted speed changes\"\nwait 2\n"
                                        "assert_model /vehicles/0/behaviour/type == \"scripted\"\n"),
            0);
  fs::remove_all(dir);
}

// A drop-down's entry is one edit, undone as one: a vehicle's behaviour and zones, picked from
// their lists as a user does (the list opens on a click, an entry closes it).
TEST(GuiEdit, ADropDownEntryIsOneUndoableEdit) {
  const std::string dir = temp_dir("choice");
  const std::string body = "open " + write_light(dir) + "\nwait 2\n"
                           "click_item vehicle:v1\nwait 1\n"
                           "scroll_item \"Vehicle label\" -20\nwait 2\n"  // the editor's end in view
                           "assert_model /vehicles/0/behaviour/type == \"constant\"\n"
                           "click_item Behaviour\nwait 2\n"
                           "click_item \"Behaviour:scripted speed changes\"\nwait 2\n"
                           "assert_model /vehicles/0/behaviour/type == \"scripted\"\n"
                           "assert_count /vehicles/0/behaviour/changes 1\n"
                           "assert_state undo == 1\n"
                           "click_item Zones\nwait 2\n"
                           "click_item \"Zones:headway (gap + time gap)\"\nwait 2\n"
                           "assert_model /vehicles/0/zones/type == \"headway\"\n"
                           "assert_state undo == 2\n"
                           "click_item Zones\nwait 2\n"
                           "click_item \"Zones:headway (gap + time gap)\"\nwait 2\n"
                           "assert_state undo == 2\n"  // the entry already chosen: no edit
                           "undo\nwait 2\n"
                           "assert_model /vehicles/0/zones/type == \"offsets\"\n"
                           "assert_model /vehicles/0/behaviour/type == \"scripted\"\n";
  EXPECT_EQ(run_script_text(dir, body), 0);
  fs::remove_all(dir);
}
