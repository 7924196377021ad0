// Tests of the GUI's live feedback: the last result stays on screen (marked stale) while the
// current edit is planned, the road is drawn even without any plan, the first plan is shown
// before the complete result, Cancel keeps the last complete result, a drag re-plans while it
// moves, a worker's result wakes the frame loop, and `merge-studio bench --gui` prints its table.
#include <gtest/gtest.h>
#include <stdio.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "app_state.hpp"
#include "gui.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/simulator.hpp"
#include "render/image.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

namespace {

using Clock = std::chrono::steady_clock;

/// Polls the worker like the UI's frames do until `done` (false on timeout).
bool poll_until(gui::AppState& app, const std::function<bool()>& done, double seconds,
                const std::function<void()>& each = {}) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    gui::poll_worker(app);
    if (each) each();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

/// Pixels of `img` inside the item's rectangle within `tol` of the colour.
int count_colour(const render::Image& img, const gui::AppState::Rect& r, render::Rgba c, int tol) {
  int n = 0;
  for (int y = static_cast<int>(r.min.y) + 1; y < static_cast<int>(r.max.y) - 1; ++y)
    for (int x = static_cast<int>(r.min.x) + 1; x < static_cast<int>(r.max.x) - 1; ++x)
      if (render::colour_distance(img.at(x, y), c) <= tol) ++n;
  return n;
}

constexpr render::Rgba kAsphalt{95, 95, 100, 255};  // views.cpp: the road
constexpr render::Rgba kWhite{255, 255, 255, 255};

}  // namespace

TEST(GuiLive, FirstPlanIsShownBeforeTheCompleteResult) {
  gui::AppState app;
  const scenario::Scenario s = light_scenario();
  gui::set_document(app, s, "", false);
  std::optional<gui::PlanOutcome> first_live;
  int live_before_result = -1;
  ASSERT_TRUE(poll_until(app, [&] { return gui::plan_idle(app); }, 120, [&] {
    if (app.live && !first_live) first_live = app.live;
    if (app.results_accepted == 1 && live_before_result < 0) live_before_result = app.live_updates;
  }));
  ASSERT_TRUE(app.result && app.result->ok) << (app.result ? app.result->error : "");
  EXPECT_FALSE(app.result->partial);
  ASSERT_GE(live_before_result, 1) << "no partial outcome before the complete result";
  ASSERT_TRUE(first_live.has_value());
  EXPECT_TRUE(first_live->preview);
  EXPECT_EQ(first_live->generation, app.generation);
  // The preview is the first plan itself: the planned trajectory of the initial problem.
  dmdp::Planner planner;
  const dmdp::PlanResult plan = planner.plan(sim::initial_problem(s), s.planner.lattice);
  ASSERT_TRUE(plan.feasible());
  const auto& ego = first_live->figures.egos.at(0);
  ASSERT_EQ(ego.l_m.size(), plan.trajectory.size());
  for (std::size_t i = 0; i < plan.trajectory.size(); ++i) {
    EXPECT_DOUBLE_EQ(ego.t_s[i], plan.trajectory[i].t_s);
    EXPECT_DOUBLE_EQ(ego.l_m[i], plan.trajectory[i].l_m);
  }
  // The complete result is the closed loop: one record a control period, both planners.
  const auto& full = app.result->figures.egos;
  ASSERT_EQ(full.size(), 2u);
  EXPECT_NEAR(full[0].t_s[1] - full[0].t_s[0], s.planner.control_period_s, 1e-9);
  EXPECT_GT(full[0].t_s.size(), plan.trajectory.size());
}

TEST(GuiLive, FrameWakeEndsAWaitUntilCleared) {
  gui::FrameWake w;
  auto now = Clock::now();
  EXPECT_FALSE(w.wait_until(now + std::chrono::milliseconds(20)));
  EXPECT_GE(Clock::now() - now, std::chrono::milliseconds(20));  // it waited
  int hooked = 0;
  w.set_hook([&] { ++hooked; });
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    w.wake();
  });
  EXPECT_TRUE(w.wait_until(Clock::now() + std::chrono::seconds(60)));  // woken, not timed out
  t.join();
  EXPECT_EQ(hooked, 1);
  EXPECT_TRUE(w.wait_until(Clock::now() + std::chrono::seconds(60)));  // until cleared
  w.clear();
  EXPECT_FALSE(w.wait_until(Clock::now() + std::chrono::milliseconds(5)));
  w.set_hook({});
  w.wake();
  EXPECT_EQ(hooked, 1);
}

TEST(GuiLive, EveryOutcomeOfTheWorkerWakesTheFrameLoop) {
  // Frames that wait on the FrameWake alone, never on a timeout, see every outcome of a job: a
  // lost wake-up would leave a wait to time out.
  gui::AppState app;
  gui::set_document(app, light_scenario(), "", false);
  int wakes = 0;
  for (;;) {
    app.frame_wake->clear();  // as a frame does before it takes the results
    gui::poll_worker(app);
    if (gui::plan_idle(app)) break;
    ASSERT_TRUE(app.frame_wake->wait_until(Clock::now() + std::chrono::seconds(60)))
        << "the worker published without a wake-up";
    ++wakes;
  }
  ASSERT_TRUE(app.result && app.result->ok);
  EXPECT_EQ(app.result->generation, app.generation);
  EXPECT_GE(app.live_updates, 1);  // the first plan, at least, came before the result
  EXPECT_GE(wakes, 2);
}

TEST(GuiLive, CancelKeepsTheLastCompleteResult) {
  gui::AppState app;
  gui::set_document(app, light_scenario(), "", false);
  ASSERT_TRUE(poll_until(app, [&] { return gui::plan_idle(app); }, 120));
  ASSERT_TRUE(app.result && app.result->ok);
  const std::uint64_t complete_gen = app.result->generation;
  const double v0 = app.result->scenario.ego.v_mps;
  gui::apply_edit(app, [](scenario::Scenario& x) { x.ego.v_mps += 2.0; });
  EXPECT_FALSE(gui::plan_idle(app));
  gui::cancel_plan(app);
  EXPECT_TRUE(app.cancelled);
  ASSERT_TRUE(poll_until(app, [&] { return !app.worker->busy(); }, 60));
  gui::poll_worker(app);
  EXPECT_TRUE(gui::plan_idle(app));  // nothing more is coming
  EXPECT_EQ(app.result->generation, complete_gen);
  EXPECT_DOUBLE_EQ(app.result->scenario.ego.v_mps, v0);
  EXPECT_FALSE(app.live.has_value());
  // The next edit plans again.
  gui::apply_edit(app, [](scenario::Scenario& x) { x.ego.v_mps += 1.0; });
  EXPECT_FALSE(app.cancelled);
  ASSERT_TRUE(poll_until(app, [&] { return gui::plan_idle(app); }, 120));
  EXPECT_EQ(app.result->generation, app.generation);
  EXPECT_DOUBLE_EQ(app.result->scenario.ego.v_mps, v0 + 3.0);
}

TEST(GuiLive, ADragIsPlannedWhileItMovesThrottled) {
  gui::AppState app;
  gui::set_document(app, light_scenario(), "", false);
  ASSERT_TRUE(poll_until(app, [&] { return gui::plan_idle(app); }, 120));
  const double v0 = app.doc.scenario.ego.v_mps;
  // A slider gesture: one change a 16 ms frame for 3 s, the widget active throughout.
  const auto start = Clock::now();
  const std::uint64_t shown0 = app.shown_updates;
  std::set<std::uint64_t> submitted;
  int frames = 0;
  double last_v = v0;
  while (Clock::now() - start < std::chrono::seconds(3)) {
    gui::begin_frame(app);
    last_v = v0 + 0.01 * ++frames;
    app.draft.ego.v_mps = last_v;
    gui::commit_edits(app, true);
    submitted.insert(app.planned_generation);
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
  }
  const std::uint64_t shown_during = app.shown_updates - shown0;
  const std::uint64_t gen_at_release = app.generation;
  gui::begin_frame(app);
  gui::commit_edits(app, false);  // released
  EXPECT_GE(shown_during, 2u) << "the figures must change while the drag moves";
  // Throttled: far fewer jobs than changes (at most one each kDragSubmitPeriodMs).
  EXPECT_GE(submitted.size(), 2u);
  EXPECT_LE(submitted.size(), static_cast<std::size_t>(3000 / gui::kDragSubmitPeriodMs) + 2);
  EXPECT_LT(submitted.size(), static_cast<std::size_t>(frames));
  EXPECT_EQ(app.doc.undo.size(), 1u);  // one undo step for the gesture
  // The last value is always planned.
  ASSERT_TRUE(poll_until(app, [&] { return gui::plan_idle(app); }, 120));
  EXPECT_EQ(app.result->generation, gen_at_release);
  EXPECT_DOUBLE_EQ(app.result->scenario.ego.v_mps, last_v);
}

TEST(GuiLive, InvalidEditKeepsTheStaleFiguresAndTheRoad) {
  const std::string dir = temp_dir("stale");
  const std::string scn = dir + "/light.json";
  scenario::save_scenario(light_scenario(), scn);
  const std::string shot = dir + "/stale.png";
  std::ofstream(dir + "/t.script")
      << "wait_idle 120\n"
         "assert_state plan_ok == true\n"
         "assert_state stale == false\n"
         "click_item \"Lane end [m]/input\"\n"  // typed: an invalid value is kept, not planned
         "key ctrl+a\n"
         "type 10\n"
         "key enter\n"
         "assert_state invalid == true\n"
         "click_item \"Merge start [m]/input\"\n"  // a second invalid edit
         "key ctrl+a\n"
         "type 300\n"
         "key enter\n"
         "assert_model /road/merge_start_m == 300\n"
         "wait 3\n"
         "assert_state stale == true\n"
         "assert_item figure:position\n"
         "screenshot \"" + shot + "\"\n";
  gui::GuiOptions o;
  o.offscreen = true;
  o.scenario = scn;
  o.script = dir + "/t.script";
  o.state_dir = dir;
  gui::AppState::Rect fig, bird;
  ASSERT_EQ(gui::run_offscreen(o, [&](gui::AppState& app) {
              fig = app.items.at("figure:position");
              bird = app.items.at("birdseye");
            }),
            0);
  render::Image img;
  std::string err;
  ASSERT_TRUE(render::read_png(shot, &img, &err)) << err;
  // The figure is still drawn (not a white "No plan yet" box), and so is the road.
  const int area = static_cast<int>((fig.max.x - fig.min.x) * (fig.max.y - fig.min.y));
  EXPECT_LT(count_colour(img, fig, kWhite, 2), area * 97 / 100);
  EXPECT_GT(count_colour(img, bird, kAsphalt, 3), 1000);
  fs::remove_all(dir);
}

TEST(GuiLive, WithoutAnyPlanTheBirdseyeViewShowsTheScenarioAtTimeZero) {
  const std::string dir = temp_dir("noplan");
  scenario::Scenario s = light_scenario();
  s.planner.lattice.memory_budget_bytes = 1 << 16;  // refused
  const std::string scn = dir + "/refused.json";
  scenario::save_scenario(s, scn);
  const std::string shot = dir + "/noplan.png";
  std::ofstream(dir + "/t.script") << "wait_idle 60\n"
                                      "assert_state plan_ok == false\n"
                                      "assert_state plan_error contains Refused\n"
                                      "screenshot \"" + shot + "\"\n";
  gui::GuiOptions o;
  o.offscreen = true;
  o.scenario = scn;
  o.script = dir + "/t.script";
  o.state_dir = dir;
  gui::AppState::Rect bird;
  ASSERT_EQ(gui::run_offscreen(o, [&](gui::AppState& app) { bird = app.items.at("birdseye"); }), 0);
  render::Image img;
  std::string err;
  ASSERT_TRUE(render::read_png(shot, &img, &err)) << err;
  EXPECT_GT(count_colour(img, bird, kAsphalt, 3), 1000);             // the road
  EXPECT_GT(count_colour(img, bird, {200, 20, 20, 255}, 30), 20);     // the speed-limit signs
  EXPECT_GT(count_colour(img, bird, {235, 235, 235, 255}, 2), 50);   // the vehicles' boxes
  fs::remove_all(dir);
}

TEST(GuiLive, CancelButtonAndScriptKeys) {
  const std::string dir = temp_dir("cancel");
  scenario::Scenario s = scenario::load_scenario(kSource + "/scenarios/paper_scenario2.json");
  const std::string scn = dir + "/s2.json";
  scenario::save_scenario(s, scn);
  std::ofstream(dir + "/t.script") << "wait_idle 300\n"
                                      "set /ego/v_mps 21\n"
                                      "wait 1\n"
                                      "assert_state idle == false\n"
                                      "click_item Cancel##plan\n"
                                      "wait_idle 60\n"
                                      "assert_state cancelled == true\n"
                                      "assert_state partial == false\n"
                                      "assert_state stale == true\n"
                                      "set /ego/v_mps 22\n"
                                      "assert_state cancelled == false\n"
                                      "cancel\n"
                                      "assert_state cancelled == true\n";
  gui::GuiOptions o;
  o.offscreen = true;
  o.scenario = scn;
  o.script = dir + "/t.script";
  o.state_dir = dir;
  double result_v = 0;
  ASSERT_EQ(gui::run_offscreen(o, [&](gui::AppState& app) {
              result_v = app.result ? app.result->scenario.ego.v_mps : -1;
            }),
            0);
  EXPECT_DOUBLE_EQ(result_v, s.ego.v_mps);  // the complete result of the file, not 21 or 22
  fs::remove_all(dir);
}

TEST(GuiLive, BenchGuiPrintsEveryRow) {
  const std::string dir = temp_dir("bench");
  const std::vector<std::string> names = {"paper_scenario1", "paper_scenario2"};
  for (const std::string& name : names) {
    scenario::Scenario s = scenario::load_scenario(kSource + "/scenarios/" + name + ".json");
    s.planner.lattice.dt_s = 1.0;  // a cheap grid and a short run: the table, not the figures
    s.planner.lattice.dj_mps3 = 1.0;
    s.planner.lattice.horizon_steps = 8;
    s.sim.duration_s = 12;
    scenario::save_scenario(s, dir + "/" + name + ".json");
  }
  const std::string out = dir + "/out.txt";
  const std::string cmd = kBinary + " bench --gui --size 1280x720 --scenarios " + dir + " > " +
                          out + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("| scenario | edit | first plan ms | full result ms | updates/s |"),
            std::string::npos) << text;
  for (const std::string& scn : names)
    for (const char* edit : {"typed vehicle speed", "slider drag", "speed-limit point drag",
                             "add vehicle"}) {
      // A row with measured numbers; drags also have updates/s.
      const bool drag = std::string(edit).find("drag") != std::string::npos;
      const std::regex row("\\| " + scn + " \\| " + edit + " \\| [0-9]+ \\| [0-9]+ \\| " +
                           (drag ? "[0-9.]+" : "-") + " \\|");
      EXPECT_TRUE(std::regex_search(text, row)) << scn << " / " << edit << "\n" << text;
    }
  fs::remove_all(dir);
}

TEST(GuiLive, TheSimulatorReportsEveryStepAsTheRunGrows) {
  // The hook the worker streams partial runs with (sim::SimOptions::on_step).
  const scenario::Scenario s = light_scenario();
  std::vector<std::size_t> sizes;
  sim::SimOptions o;
  o.on_step = [&](const sim::Run& run) { sizes.push_back(run.steps.size()); };
  const sim::Run run = sim::simulate(s, o);
  ASSERT_FALSE(sizes.empty());
  // Once a planned step, with the run so far; the last record (planned = false) ends the call.
  ASSERT_EQ(sizes.size(), run.steps.size() - 1);
  for (std::size_t i = 0; i < sizes.size(); ++i) EXPECT_EQ(sizes[i], i + 1);
  // A hook that throws stops the run there.
  int calls = 0;
  o.on_step = [&](const sim::Run&) {
    if (++calls == 3) throw std::runtime_error("stop");
  };
  EXPECT_THROW(sim::simulate(s, o), std::runtime_error);
  EXPECT_EQ(calls, 3);
}
