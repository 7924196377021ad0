// A/B comparison: a pinned result is drawn under the current one in every figure, unchanged by
// later edits, and the Metrics tab gives A's values and the differences.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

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
