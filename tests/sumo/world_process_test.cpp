// The worker as a child process: a worker that never answers, dies, is killed or hangs mid-run is
// a WorldError within the deadline, naming what was asked; the World then starts a new worker.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>

#include "merge/sumo/world.hpp"
#include "sumo_test_util.hpp"

using namespace merge;
using Clock = std::chrono::steady_clock;

namespace {

/// The error a World raises, and how long it took.
struct Refusal {
  std::string what;
  double seconds = 0;
};

template <class F>
Refusal refusal(F&& f) {
  const auto t0 = Clock::now();
  try {
    f();
  } catch (const sumo::WorldError& e) {
    return {e.what(), std::chrono::duration<double>(Clock::now() - t0).count()};
  }
  ADD_FAILURE() << "no WorldError";
  return {};
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

sumo::Episode small_episode() {
  return sumo::make_episode(sumo_test::paper_scenario(1), sumo_test::sumo_traffic(1200, 1),
                            sumo::EgoDriver::kExternal, sumo_test::files());
}

}  // namespace

TEST(WorldProcess, AWorkerThatNeverGreetsTimesOut) {
  sumo::WorldOptions o;
  o.worker_command = {"/bin/sleep", "30"};
  o.start_timeout_s = 0.5;
  const Refusal r = refusal([&] { sumo::World w(o); });
  EXPECT_TRUE(contains(r.what, "no answer to the greeting within 0.5 s; it was stopped")) << r.what;
  EXPECT_GE(r.seconds, 0.45);
  EXPECT_LT(r.seconds, 3.0);
}

TEST(WorldProcess, AWorkerThatExitsIsReportedWithItsStatusAndLog) {
  sumo::WorldOptions o;
  o.worker_command = {"/bin/sh", "-c", "echo 'cannot load libsumo' >&2; exit 3"};
  const Refusal r = refusal([&] { sumo::World w(o); });
  EXPECT_TRUE(contains(r.what, "ended during the greeting (exited with status 3)")) << r.what;
  EXPECT_TRUE(contains(r.what, "cannot load libsumo")) << r.what;
}

TEST(WorldProcess, AProgramThatIsNotAWorkerIsRefused) {
  sumo::WorldOptions o;
  o.worker_command = {"/bin/sh", "-c", "printf 'hello world, not a frame' >&3; sleep 5"};
  o.start_timeout_s = 2;
  const Refusal r = refusal([&] { sumo::World w(o); });
  EXPECT_FALSE(r.what.empty());
  EXPECT_LT(r.seconds, 3.0);
  o.worker_command = {"/nonexistent/merge-studio-sumo-worker"};
  const Refusal missing = refusal([&] { sumo::World w(o); });
  EXPECT_TRUE(contains(missing.what, "/nonexistent/merge-studio-sumo-worker")) << missing.what;
}

TEST(WorldProcess, WithoutSumoTheWorldSaysSo) {
  if (sumo::built_with_sumo()) GTEST_SKIP() << "built with SUMO";
  const Refusal r = refusal([&] { sumo::World w; });
  EXPECT_TRUE(contains(r.what, "built without SUMO")) << r.what;
}

TEST(WorldProcess, AKilledWorkerIsAClearErrorAndTheNextLoadStartsAnother) {
  MERGE_REQUIRE_SUMO();
  const sumo::Episode e = small_episode();
  sumo::World w;
  w.load(e);
  w.step({22.2, false});
  const pid_t first = w.worker_pid();
  ASSERT_GT(first, 0);
  ASSERT_EQ(kill(first, SIGKILL), 0);
  const Refusal r = refusal([&] { w.step({22.2, false}); });
  EXPECT_TRUE(contains(r.what, "SUMO worker ended during a step (killed by signal 9")) << r.what;
  EXPECT_LT(r.seconds, 3.0);
  EXPECT_EQ(w.worker_pid(), -1);
  // Until a new episode is loaded, steps are refused (saying why).
  EXPECT_TRUE(contains(refusal([&] { w.step({22.2, false}); }).what, "killed by signal 9"));
  const sumo::WorldState s = w.load(e);
  EXPECT_NE(w.worker_pid(), first);
  EXPECT_TRUE(s.ego_present);
  EXPECT_EQ(w.step({22.2, false}).ego.lane, 0);
}

TEST(WorldProcess, AHungWorkerTimesOutAndIsStopped) {
  MERGE_REQUIRE_SUMO();
  sumo::WorldOptions o;
  o.step_timeout_s = 0.5;
  sumo::World w(o);
  w.load(small_episode());
  const pid_t pid = w.worker_pid();
  ASSERT_EQ(kill(pid, SIGSTOP), 0);  // alive, never answering
  const Refusal r = refusal([&] { w.step({22.2, false}); });
  EXPECT_TRUE(contains(r.what, "no answer to a step within 0.5 s; it was stopped")) << r.what;
  EXPECT_GE(r.seconds, 0.45);
  EXPECT_LT(r.seconds, 3.0);
  EXPECT_NE(kill(pid, 0), 0);  // gone (killed and reaped)
}

TEST(WorldProcess, SumoRefusingAnEpisodeLeavesTheWorldUsable) {
  MERGE_REQUIRE_SUMO();
  sumo::Episode bad = small_episode();
  bad.net_file = "/nonexistent/road.net.xml";
  sumo::World w;
  const Refusal r = refusal([&] { w.load(bad); });
  EXPECT_TRUE(contains(r.what, "start")) << r.what;
  EXPECT_TRUE(contains(r.what, "road.net.xml")) << r.what;
  const sumo::WorldState s = w.load(small_episode());
  EXPECT_TRUE(s.ego_present);
}
