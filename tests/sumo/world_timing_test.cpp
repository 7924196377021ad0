// Timing of a 40 s episode at 0.1 s steps through the worker (printed, not asserted beyond sanity):
// the cost of a step request with its snapshot against the same steps run inside the worker.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "merge/sumo/world.hpp"
#include "sumo_test_util.hpp"

using namespace merge;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Timing {
  double load_ms = 0, steps_ms = 0, mean_vehicles = 0;
};

Timing time_episode(sumo::World& w, const sumo::Episode& e, int steps) {
  Timing t;
  auto t0 = Clock::now();
  sumo::WorldState st = w.load(e);
  t.load_ms = ms_since(t0);
  t0 = Clock::now();
  for (int k = 0; k < steps; ++k) {
    st = w.step({st.ego.v_mps, false});
    t.mean_vehicles += static_cast<double>(st.vehicles.size() + 1) / steps;
  }
  t.steps_ms = ms_since(t0);
  return t;
}

}  // namespace

TEST(SumoTiming, FortySecondEpisodeThroughTheWorker) {
  MERGE_REQUIRE_SUMO();
  const int steps = 400;  // 40 s at 0.1 s
  sumo::World w;
  for (const double flow : {450.0, 1200.0}) {
    const sumo::Episode e = sumo::make_episode(sumo_test::paper_scenario(1),
                                               sumo_test::sumo_traffic(flow, 1),
                                               sumo::EgoDriver::kExternal, sumo_test::files());
    time_episode(w, e, steps);  // warm caches (files, the worker's first load)
    const Timing t = time_episode(w, e, steps);
    // The same episode with its 400 steps again: the warm-up alone (one request of 600 steps)
    // gives SUMO's cost per step without the per-step round trip.
    sumo::Episode longer = e;
    longer.warmup_steps += steps;
    const auto t0 = Clock::now();
    w.load(longer);
    const double load_longer_ms = ms_since(t0);
    const double sumo_ms = load_longer_ms - t.load_ms;
    std::printf("[ timing ] %4.0f veh/h, %.1f vehicles on average: load %.1f ms, 400 steps %.1f ms "
                "(%.3f ms a step); SUMO alone %.1f ms for the same steps; round trip and snapshot "
                "%.3f ms a step\n",
                flow, t.mean_vehicles, t.load_ms, t.steps_ms, t.steps_ms / steps, sumo_ms,
                (t.steps_ms - sumo_ms) / steps);
    RecordProperty(flow < 1000 ? "steps_ms_450" : "steps_ms_1200", static_cast<int>(t.steps_ms));
    EXPECT_GT(t.mean_vehicles, 5);
    EXPECT_LT(t.steps_ms, 60000.0);
  }
}
