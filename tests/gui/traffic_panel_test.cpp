// The Traffic panel, driven by a script offscreen: the paper's scenario 1 switched to SUMO by
// clicking, its flow and seed typed, undo, the Krauss model and cooperative yielding clicked, a
// refused value, the SUMO run and the saved block; refused values named and outlined as on
// screen.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using merge_test::kSource;

namespace {

/// The paper's scenario 1 with a shorter horizon and run, so that a SUMO run takes seconds.
std::string write_light_scenario1(const std::string& dir) {
  scenario::Scenario s = scenario::load_scenario(kSource + "/scenarios/paper_scenario1.json");
  s.planner.lattice.horizon_steps = 10;
  s.sim.duration_s = 20;
  const std::string p = dir + "/scenario1.json";
  scenario::save_scenario(s, p);
  return p;
}

// The traffic panel is tall: a 1280x900 window shows all of it.
int run_script(const std::string& script, const std::string& state,
               const std::function<void(gui::AppState&)>& on_exit) {
  gui::GuiOptions o = merge_test::script_options(script, state);
  o.height = 900;
  return gui::run_offscreen(o, on_exit);
}

}  // namespace

TEST(GuiTraffic, SwitchToSumoEditFlowAndSeedUndoRunAndSave) {
#ifndef MERGE_TEST_WITH_SUMO
  GTEST_SKIP() << "built without SUMO (install sumo and sumo-tools, then configure again)";
#endif
  const std::string dir = merge_test::temp_dir("traffic");
  const std::string scn = write_light_scenario1(dir), out = dir + "/saved.json";
  const std::string script = dir + "/traffic.script";
  std::ofstream(script)
      << "open " << scn << "\n"
      << "wait_idle 300\n"
         "assert_state plan_ok == true\n"
         "assert_state vehicles_seen == 2\n"  // the internal world: the listed vehicles only
         "click_item \"tab:Traffic\"\n"
         "wait 2\n"
         "click_item \"Engine: SUMO\"\n"
         "assert_model /traffic/engine == sumo\n"
         "assert_state undo == 1\n"
         "click_item \"Total flow [veh/h]/input\"\n"
         "type 1800\n"
         "key enter\n"
         "wait 2\n"
         "assert_model /traffic/lane_flows_vph/0 == 900 1e-9\n"
         "assert_model /traffic/lane_flows_vph/1 == 900 1e-9\n"
         "assert_state undo == 2\n"  // four typed characters: one step
         "click_item \"Seed\"\n"
         "type 7\n"
         "key enter\n"
         "wait 2\n"
         "assert_model /traffic/seed == 7\n"
         "assert_state undo == 3\n"
         "key ctrl+z\n"
         "assert_model /traffic/seed == 1\n"
         "assert_model /traffic/lane_flows_vph/0 == 900 1e-9\n"
         "click_item \"Next seed\"\n"
         "wait 2\n"
         "assert_model /traffic/seed == 2\n"
         "click_item \"Model: Krauss\"\n"
         "assert_model /traffic/car_following/model == krauss\n"
         "click_item \"Cooperative yielding\"\n"
         "assert_model /traffic/cooperative/enabled == true\n"
         "assert_state undo == 5\n"
         // A refused value: the validation names the field, the status bar shows it; undo.
         "click_item \"Lane 1 (target) [veh/h]/input\"\n"
         "type -5\n"
         "key enter\n"
         "wait 2\n"
         "assert_state invalid == true\n"
         "assert_state validation_error contains lane_flows_vph\n"
         "key ctrl+z\n"
         "assert_state invalid == false\n"
         "assert_model /traffic/lane_flows_vph/0 == 900 1e-9\n"
         "wait_idle 300\n"
         "assert_state plan_ok == true\n"
         "assert_state vehicles_seen > 2\n"  // SUMO's flow vehicles besides the listed two
         "save " << out << "\n"
      << "assert_file " << out << " /traffic/engine == sumo\n"
      << "assert_file " << out << " /traffic/lane_flows_vph/1 == 900 1e-9\n"
      << "assert_file " << out << " /traffic/seed == 2\n"
      << "assert_file " << out << " /traffic/car_following/sigma == 0.5\n";
  std::size_t seen = 0;
  const int rc = run_script(script, dir + "/state", [&](gui::AppState& app) {
    if (app.result) seen = app.result->figures.vehicles.size();
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GT(seen, 2u);
  const scenario::Scenario saved = scenario::load_scenario(out);
  EXPECT_EQ(saved.traffic.engine, scenario::TrafficEngine::kSumo);
  EXPECT_EQ(saved.traffic.seed, 2);
  EXPECT_DOUBLE_EQ(saved.traffic.total_flow_vph(), 1800.0);
  EXPECT_EQ(saved.traffic.car_following.model, scenario::CarFollowModel::kKrauss);
  EXPECT_TRUE(saved.traffic.cooperation.enabled);
  fs::remove_all(dir);
}

// A refused total flow or seed names the field typed into and outlines it; the total's message
// names the lane flow it gave too, and the pointer stays precise. (No SUMO run: the validation
// is the same with either engine.)
TEST(GuiTraffic, RefusedTotalFlowAndSeedNameTheFieldsTypedInto) {
  const std::string dir = merge_test::temp_dir("traffic_errors");
  const std::string scn = write_light_scenario1(dir), script = dir + "/errors.script";
  const std::string flow_png = dir + "/flow.png", seed_png = dir + "/seed.png";
  std::ofstream(script)
      << "open " << scn << "\nwait 2\n"
      << "click_item \"tab:Traffic\"\nwait 2\n"
      << merge_test::type_into("Total flow [veh/h]/input", "-100") << "key enter\nwait 2\n"
      << "assert_state validation_error == \"Total flow [veh/h]: Lane 1 (target) [veh/h] must be "
         ">= 0, got -50 (/traffic/lane_flows_vph/0)\"\n"
         "assert_state error_field == \"Total flow [veh/h]\"\n"
         "screenshot " << flow_png << "\n"
      << "key ctrl+z\nwait 1\n"
      << merge_test::type_into("Seed", "3000000000") << "key enter\nwait 2\n"
      << "assert_state validation_error == \"Seed: must be in [0, 2147483647], got 3000000000 "
         "(/traffic/seed)\"\n"
         "assert_state error_field == Seed\n"
         "screenshot " << seed_png << "\n"
      << "key ctrl+z\nwait 1\n"
      << merge_test::type_into("Lane 2 [veh/h]/input", "-5") << "key enter\nwait 2\n"
      << "assert_state validation_error == \"Lane 2 [veh/h]: must be >= 0, got -5 "
         "(/traffic/lane_flows_vph/1)\"\n";
  gui::AppState::Rect total{}, seed{};
  const int rc = run_script(script, dir + "/state", [&](gui::AppState& app) {
    total = app.items["Total flow [veh/h]"];
    seed = app.items["Seed"];
  });
  ASSERT_EQ(rc, 0);
  EXPECT_GT(merge_test::red_pixels_around(flow_png, total), 100);
  EXPECT_LT(merge_test::red_pixels_around(flow_png, seed), 20);
  EXPECT_GT(merge_test::red_pixels_around(seed_png, seed), 100);
  EXPECT_LT(merge_test::red_pixels_around(seed_png, total), 20);
  fs::remove_all(dir);
}
