// Road positions <-> SUMO positions, hand-computed on the layout of road_network.hpp.
#include <gtest/gtest.h>

#include "merge/sumo/position_map.hpp"
#include "sumo_test_util.hpp"

using namespace merge;
using sumo::LanePosition;
using sumo::RoadPosition;

namespace {

sumo::Network network() {
  // The limit points cut the ramp at 0 m and the section at 300 m.
  return sumo::make_network(sumo_test::test_road(dmdp::SpeedLimit{{{0, 20}, {300, 27}}}, -600, 1100));
}

void expect_at(const LanePosition& p, const std::string& edge, int lane, double pos_m) {
  EXPECT_EQ(p.edge, edge);
  EXPECT_EQ(p.lane, lane);
  EXPECT_DOUBLE_EQ(p.pos_m, pos_m);
}

}  // namespace

TEST(PositionMap, RoadToSumo) {
  const sumo::Network n = network();
  expect_at(sumo::to_sumo(n, {0, -10}), "ramp0", 0, 40);      // ramp from -50 m
  expect_at(sumo::to_sumo(n, {0, 0}), "ramp1", 0, 0);
  expect_at(sumo::to_sumo(n, {0, 199.5}), "ramp1", 0, 199.5);
  expect_at(sumo::to_sumo(n, {0, 200}), "merge0", 0, 0);      // a boundary belongs downstream
  expect_at(sumo::to_sumo(n, {0, 320}), "merge1", 0, 20);
  expect_at(sumo::to_sumo(n, {0, 550}), "merge1", 0, 250);    // the very end of the lane
  expect_at(sumo::to_sumo(n, {1, -30}), "main_in", 0, 570);
  expect_at(sumo::to_sumo(n, {2, -30}), "main_in", 1, 570);
  expect_at(sumo::to_sumo(n, {1, 250}), "merge0", 1, 50);
  expect_at(sumo::to_sumo(n, {2, 250}), "merge0", 2, 50);
  expect_at(sumo::to_sumo(n, {1, 550}), "main_out", 0, 0);
  expect_at(sumo::to_sumo(n, {2, 1100}), "main_out", 1, 550);
  EXPECT_THROW(sumo::to_sumo(n, {0, 550.5}), std::out_of_range);  // beyond the lane end
  EXPECT_THROW(sumo::to_sumo(n, {0, -60}), std::out_of_range);    // before the ramp
  EXPECT_THROW(sumo::to_sumo(n, {3, 0}), std::out_of_range);      // a lane the road lacks
  EXPECT_THROW(sumo::to_sumo(n, {1, 1200}), std::out_of_range);
}

TEST(PositionMap, SumoToRoad) {
  const sumo::Network n = network();
  auto road = [&](const std::string& lane_id, double pos) { return sumo::to_road(n, lane_id, pos); };
  ASSERT_TRUE(road("ramp0_0", 40));
  EXPECT_EQ(road("ramp0_0", 40)->lane, 0);
  EXPECT_DOUBLE_EQ(road("ramp0_0", 40)->l_m, -10);
  EXPECT_EQ(road("merge1_0", 20)->lane, 0);
  EXPECT_DOUBLE_EQ(road("merge1_0", 20)->l_m, 320);
  EXPECT_EQ(road("merge1_2", 20)->lane, 2);
  EXPECT_EQ(road("main_in_0", 570)->lane, 1);
  EXPECT_DOUBLE_EQ(road("main_in_0", 570)->l_m, -30);
  EXPECT_EQ(road("main_out_1", 3)->lane, 2);
  EXPECT_DOUBLE_EQ(road("main_out_1", 3)->l_m, 553);
  EXPECT_FALSE(road("main_out_2", 3));       // main_out has 2 lanes
  EXPECT_FALSE(road(":main_200_0_0", 1));    // junction-internal lanes are not on the road
  EXPECT_FALSE(road("nowhere", 1));
  EXPECT_FALSE(road("merge0_x", 1));
}

TEST(PositionMap, RoundTripsEveryLaneAndBoundary) {
  const sumo::Network n = network();
  for (int lane = 0; lane <= 2; ++lane)
    for (double l = -600; l <= 1100; l += 12.5) {
      LanePosition p;
      try {
        p = sumo::to_sumo(n, {lane, l});
      } catch (const std::out_of_range&) {
        EXPECT_TRUE(lane == 0 ? (l < -50 || l > 550) : false) << lane << " " << l;
        continue;
      }
      const auto back = sumo::to_road(n, p);
      ASSERT_TRUE(back);
      EXPECT_EQ(back->lane, lane);
      EXPECT_DOUBLE_EQ(back->l_m, l);
    }
}

TEST(PositionMap, RouteFromTheStartingEdge) {
  const sumo::Network n = network();
  EXPECT_EQ(n.route_from(0, -10), (std::vector<std::string>{"ramp0", "ramp1", "merge0", "merge1", "main_out"}));
  EXPECT_EQ(n.route_from(0, 10), (std::vector<std::string>{"ramp1", "merge0", "merge1", "main_out"}));
  EXPECT_EQ(n.route_from(0, 250), (std::vector<std::string>{"merge0", "merge1", "main_out"}));
  EXPECT_EQ(n.route_from(1, 300), (std::vector<std::string>{"merge1", "main_out"}));
  EXPECT_EQ(n.route_from(1, 700), (std::vector<std::string>{"main_out"}));
}
