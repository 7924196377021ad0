// A/B comparison: a pinned result is drawn under the current one in every figure, unchanged by
// later edits, and the Metrics tab gives A's values and the differences; another scenario file
// can be pinned as A.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "merge/study/planner_pair.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

TEST(GuiPin, PinnedResultIsDrawnAsGhostsAndComparedInTheMetrics) {
  const std::string dir = temp_dir("pin");
  const std::string body = "open " + write_light(dir) + "\nwait_idle 300\n"
                           "click_item \"Pin as A\"\nwait 1\n"
                           "assert_state pinned == true\n"
                           "set /ego/v_mps 16\nwait_idle 300\n";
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
