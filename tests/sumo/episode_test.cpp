// Real SUMO episodes through the worker: t = 0 is the scenario's state, the ego's speed control
// integrates like constant acceleration (ballistic update), a lane change happens at the next
// step, the same seed gives the same traces byte for byte, collisions and the lane-end wall are
// reported, and SUMO's own driver drives an ego when asked.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <thread>

#include "merge/sumo/world.hpp"
#include "sumo_test_util.hpp"

using namespace merge;

namespace {

constexpr double kDt = 0.1;

sumo::Episode episode(const scenario::Scenario& s, double flow_vph, std::int64_t seed,
                      sumo::EgoDriver d = sumo::EgoDriver::kExternal) {
  return sumo::make_episode(s, sumo_test::sumo_traffic(flow_vph, seed), d, sumo_test::files());
}

/// Every vehicle's state, exactly (hex floats), one line a vehicle.
std::string trace_line(const sumo::WorldState& w) {
  std::string out;
  char buf[256];
  auto add = [&](const sumo::VehicleState& v) {
    std::snprintf(buf, sizeof buf, "%a %s %d %a %a %a %a\n", w.t_s, v.id.c_str(), v.lane, v.l_m,
                  v.v_mps, v.a_mps2, v.length_m);
    out += buf;
  };
  if (w.ego_present) add(w.ego);
  for (const auto& v : w.vehicles) add(v);
  return out;
}

/// A fixed ego policy: accelerate, then hold, then change lanes at t = 11 s.
sumo::EgoCommand policy(const sumo::WorldState& w) {
  const double a = w.t_s < 5 ? 0.8 : 0.0;
  return {w.ego.v_mps + a * kDt, std::abs(w.t_s - 11.0) < 1e-6};
}

std::string run_trace_in(sumo::World& w, const sumo::Episode& e, int steps) {
  sumo::WorldState s = w.load(e);
  std::string trace = trace_line(s);
  for (int k = 0; k < steps; ++k) {
    s = w.step(policy(s));
    trace += trace_line(s);
  }
  return trace;
}

std::string run_trace(const sumo::Episode& e, int steps) {
  sumo::World w;
  return run_trace_in(w, e, steps);
}

const sumo::VehicleState* find(const sumo::WorldState& w, const std::string& id) {
  for (const auto& v : w.vehicles)
    if (v.id == id) return &v;
  return nullptr;
}

}  // namespace

TEST(SumoEpisode, TimeZeroIsTheScenariosState) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  sumo::World w;
  const sumo::WorldState st = w.load(episode(s, 1200, 1));
  EXPECT_EQ(st.t_s, 0.0);
  ASSERT_TRUE(st.ego_present);
  EXPECT_EQ(st.ego.lane, 0);
  EXPECT_NEAR(st.ego.l_m, s.ego.l_m, 1e-9);
  EXPECT_NEAR(st.ego.v_mps, s.ego.v_mps, 1e-9);
  EXPECT_EQ(st.ego.length_m, s.ego.length_m);
  for (const auto& v : s.vehicles) {
    const sumo::VehicleState* m = find(st, v.id);
    ASSERT_TRUE(m) << v.id;
    EXPECT_EQ(m->lane, 1);
    EXPECT_NEAR(m->l_m, v.l_m, 1e-9) << v.id;
    EXPECT_NEAR(m->v_mps, v.v_mps, 1e-9) << v.id;
    // No flow vehicle within one desired headway of a listed vehicle on its lane.
    for (const auto& f : st.vehicles) {
      if (f.lane != 1 || f.id == v.id) continue;
      const double gap = f.l_m > v.l_m ? f.l_m - f.length_m - v.l_m : v.l_m - v.length_m - f.l_m;
      EXPECT_GT(gap, 2.5 + 1.0 * v.v_mps - 1e-6) << f.id << " near " << v.id;
    }
  }
  // 1200 veh/h over 60 s of warm-up: traffic on both main lanes, none on the ego's lane.
  int lane1 = 0, lane2 = 0;
  for (const auto& v : st.vehicles) {
    lane1 += v.lane == 1;
    lane2 += v.lane == 2;
  }
  EXPECT_GE(lane1, 5);
  EXPECT_GE(lane2, 5);
}

TEST(SumoEpisode, EgoSpeedControlIntegratesLikeConstantAcceleration) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  sumo::World w;
  sumo::WorldState st = w.load(episode(s, 1200, 3));
  const double l0 = st.ego.l_m, v0 = st.ego.v_mps;
  // 3 s at +0.8 m/s^2, then 2 s at -1.5 m/s^2: piecewise constant acceleration, exactly.
  for (int k = 1; k <= 50; ++k) {
    const double a = k <= 30 ? 0.8 : -1.5;
    st = w.step({st.ego.v_mps + a * kDt, false});
    const double t = k * kDt, t1 = std::min(t, 3.0), t2 = std::max(0.0, t - 3.0);
    const double v1 = v0 + 0.8 * t1, l1 = l0 + v0 * t1 + 0.4 * t1 * t1;
    EXPECT_NEAR(st.ego.v_mps, v1 - 1.5 * t2, 1e-9) << k;
    EXPECT_NEAR(st.ego.l_m, l1 + v1 * t2 - 0.75 * t2 * t2, 1e-6) << k;
    EXPECT_NEAR(st.ego.a_mps2, a, 1e-9) << k;
    EXPECT_NEAR(st.t_s, t, 1e-9);
  }
}

TEST(SumoEpisode, LaneChangeHappensAtTheNextStep) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  sumo::World w;
  sumo::WorldState st = w.load(episode(s, 0, 1));  // no flow: nothing in the way
  // A lane change asked for before the merge section is not made (there is no lane beside).
  st = w.step({st.ego.v_mps, true});
  EXPECT_EQ(st.ego.lane, 0);
  while (st.ego.l_m < s.road.merge_start_m + 20) st = w.step({st.ego.v_mps, false});
  EXPECT_EQ(st.ego.lane, 0);
  const double l_before = st.ego.l_m, v = st.ego.v_mps;
  st = w.step({v, true});
  EXPECT_EQ(st.ego.lane, 1);
  EXPECT_NEAR(st.ego.l_m, l_before + v * kDt, 1e-6);  // the longitudinal motion is unchanged
  for (int k = 0; k < 300 && st.ego_present; ++k) {    // and it stays merged, into main_out
    st = w.step({v, false});
    if (st.ego_present) {
      EXPECT_EQ(st.ego.lane, 1) << st.ego.l_m;
    }
  }
}

TEST(SumoEpisode, SameSeedSameTracesByteForByte) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  const sumo::Episode e = episode(s, 1200, 7);
  const std::string a = run_trace(e, 200), b = run_trace(e, 200);
  EXPECT_GT(a.size(), 20000u);
  EXPECT_TRUE(a == b) << "traces differ";
  // A worker that ran another episode before (SUMO reloaded in the same process) gives it too.
  sumo::World reused;
  EXPECT_EQ(run_trace_in(reused, episode(s, 2400, 9), 50).empty(), false);
  EXPECT_TRUE(run_trace_in(reused, e, 200) == a) << "a reloaded SUMO gives another trace";
  // The seed matters: another one gives other traffic (the speed factors are drawn).
  EXPECT_NE(run_trace(episode(s, 1200, 8), 200), a);
}

TEST(SumoEpisode, TheLaneEndIsAWallThatSumoDoesNotCallACollision) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  sumo::World w;
  sumo::WorldState st = w.load(episode(s, 0, 1));
  int wall_steps = 0;
  double l_prev = st.ego.l_m, v_prev = st.ego.v_mps;
  for (int k = 0; k < 400 && wall_steps < 3; ++k) {
    const double v_cmd = st.ego.v_mps + 1.0 * kDt;
    st = w.step({v_cmd, false});
    EXPECT_TRUE(st.collisions.empty());
    const bool passes = l_prev + 0.5 * (v_prev + v_cmd) * kDt > s.road.lane_end_m;
    EXPECT_EQ(st.ego_stopped_at_lane_end, passes) << k;
    if (st.ego_stopped_at_lane_end) {
      ++wall_steps;
      EXPECT_EQ(st.ego.lane, 0);
      EXPECT_NEAR(st.ego.l_m, s.road.lane_end_m, 1e-6);  // stopped at the end, in one step
      EXPECT_EQ(st.ego.v_mps, 0.0);
    }
    l_prev = st.ego.l_m;
    v_prev = st.ego.v_mps;
  }
  EXPECT_EQ(wall_steps, 3);
}

TEST(SumoEpisode, ACollisionIsReported) {
  MERGE_REQUIRE_SUMO();
  // A vehicle level with the ego in the merge section; the ego changes lanes into it.
  const scenario::Scenario s = sumo_test::ego_and_one_vehicle(300.0, 302.0);
  sumo::World w;
  sumo::WorldState st = w.load(episode(s, 0, 1));
  ASSERT_EQ(find(st, "v1")->lane, 1);
  st = w.step({20.0, true});
  EXPECT_EQ(st.ego.lane, 1);
  bool seen = false;
  for (int k = 0; k < 5 && !seen; ++k) {
    for (const auto& c : st.collisions) {
      seen = (c.collider == "ego" && c.victim == "v1") || (c.collider == "v1" && c.victim == "ego");
      if (seen) {
        EXPECT_EQ(c.lane, 1);
        EXPECT_GT(c.l_m, 295.0);
        EXPECT_LT(c.l_m, 315.0);
      }
    }
    if (!seen) st = w.step({20.0, false});
  }
  EXPECT_TRUE(seen);
}

TEST(SumoEpisode, SumosOwnDriverMergesTheEgo) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  sumo::World w;
  sumo::WorldState st = w.load(episode(s, 1200, 2, sumo::EgoDriver::kSumo));
  bool merged = false;
  double l_prev = st.ego.l_m;
  for (int k = 0; k < 400 && st.ego_present && !merged; ++k) {
    st = w.step({0.0, false});  // the command is ignored: SUMO drives
    if (!st.ego_present) break;
    EXPECT_GE(st.ego.l_m, l_prev - 1e-9);
    l_prev = st.ego.l_m;
    merged = st.ego.lane == 1;
    if (merged) {
      EXPECT_GE(st.ego.l_m, s.road.merge_start_m);
      EXPECT_LE(st.ego.l_m, s.road.lane_end_m);
    }
  }
  EXPECT_TRUE(merged);
}

TEST(SumoEpisode, CooperativeFollowersOpenAGap) {
  MERGE_REQUIRE_SUMO();
  // The ego on the acceleration lane holds 20 m/s with a target-lane vehicle 5 m behind its rear.
  const scenario::Scenario s = sumo_test::ego_and_one_vehicle(250.0, 240.0);
  auto follower_speed_after_3s = [&](bool cooperative) {
    scenario::TrafficSpec t = sumo_test::sumo_traffic(0, 1);
    t.cooperation.enabled = cooperative;
    sumo::World w;
    sumo::WorldState st = w.load(sumo::make_episode(s, t, sumo::EgoDriver::kExternal, sumo_test::files()));
    for (int k = 0; k < 30; ++k) st = w.step({20.0, false});
    EXPECT_EQ(st.ego.lane, 0);
    return find(st, "v1")->v_mps;
  };
  // Alone in its lane it keeps its speed; yielding, it brakes (at most 2 m/s^2) to open 1.5 s.
  EXPECT_NEAR(follower_speed_after_3s(false), 20.0, 1e-6);
  const double yielding = follower_speed_after_3s(true);
  EXPECT_LT(yielding, 19.0);
  EXPECT_GE(yielding, 20.0 - 2.0 * 3.0 - 1e-6);
}

TEST(SumoEpisode, WorldsSideBySideAndOnOtherThreadsDoNotInterfere) {
  MERGE_REQUIRE_SUMO();
  const auto s = sumo_test::paper_scenario(1);
  const sumo::Episode e1 = episode(s, 1200, 11), e2 = episode(s, 1600, 12);
  const std::string alone1 = run_trace(e1, 100), alone2 = run_trace(e2, 100);
  // Two worlds stepped in turn on this thread.
  sumo::World w1, w2;
  sumo::WorldState s1 = w1.load(e1), s2 = w2.load(e2);
  std::string t1 = trace_line(s1), t2 = trace_line(s2);
  for (int k = 0; k < 100; ++k) {
    s1 = w1.step(policy(s1));
    s2 = w2.step(policy(s2));
    t1 += trace_line(s1);
    t2 += trace_line(s2);
  }
  EXPECT_TRUE(t1 == alone1);
  EXPECT_TRUE(t2 == alone2);
  // Two worlds on two threads at once.
  std::string r1, r2;
  std::thread a([&] { r1 = run_trace(e1, 100); });
  std::thread b([&] { r2 = run_trace(e2, 100); });
  a.join();
  b.join();
  EXPECT_TRUE(r1 == alone1);
  EXPECT_TRUE(r2 == alone2);
}

TEST(SumoEpisode, NamesSumoUsesAreRefused) {
  scenario::Scenario s = sumo_test::ego_and_one_vehicle(0.0, 50.0);
  for (const char* id : {"ego", "flow0.3", "flow12"}) {
    s.vehicles[0].id = id;
    try {
      sumo::make_episode(s, sumo_test::sumo_traffic(1200, 1), sumo::EgoDriver::kExternal, sumo_test::files());
      ADD_FAILURE() << id << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("\"") + id + "\""), std::string::npos) << e.what();
    }
  }
}
