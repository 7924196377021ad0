// The generated road: the edges and lanes where the scenario's road says, the plain XML, and the
// network netconvert makes of it (lane lengths, the acceleration lane, the lane drop, the cache).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "merge/sumo/net_cache.hpp"
#include "merge/sumo/road_network.hpp"
#include "sumo_test_util.hpp"

using namespace merge;
using sumo::EdgeSpan;

namespace {

sumo::RoadGeometry geometry() {
  return sumo_test::test_road(dmdp::SpeedLimit{{{0, 16.7}, {100, 22.2}, {400, 27.78}}}, -630, 1150);
}

/// Every <lane id=... length=...> of a .net.xml, and the acceleration flag.
struct NetLane {
  double length_m = 0;
  bool acceleration = false;
  double speed_mps = 0;
};
std::map<std::string, NetLane> net_lanes(const std::filesystem::path& net) {
  std::ifstream in(net);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::map<std::string, NetLane> out;
  const std::regex lane(R"re(<lane id="([^"]+)"[^>]*>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), lane); it != std::sregex_iterator(); ++it) {
    const std::string tag = (*it)[0];
    std::smatch m;
    NetLane l;
    if (std::regex_search(tag, m, std::regex(R"re( length="([^"]+)")re"))) l.length_m = std::stod(m[1]);
    if (std::regex_search(tag, m, std::regex(R"re( speed="([^"]+)")re"))) l.speed_mps = std::stod(m[1]);
    l.acceleration = tag.find("acceleration=\"1\"") != std::string::npos;
    out[(*it)[1]] = l;
  }
  return out;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RoadNetwork, EdgesFollowTheRoadAndTheLimitPoints) {
  const sumo::Network n = sumo::make_network(geometry());
  // The ramp cut at the limit points 0 and 100 m, the section at 400 m; each edge's limit is the
  // smaller end of the profile over it.
  ASSERT_EQ(n.ramp_route, (std::vector<std::string>{"ramp0", "ramp1", "ramp2", "merge0", "merge1", "main_out"}));
  ASSERT_EQ(n.main_route, (std::vector<std::string>{"main_in", "merge0", "merge1", "main_out"}));
  const EdgeSpan& r0 = *n.find("ramp0");
  EXPECT_EQ(r0.start_m, -50);
  EXPECT_EQ(r0.end_m, 0);
  EXPECT_DOUBLE_EQ(r0.lane_speed_mps[0], 16.7);
  const EdgeSpan& r1 = *n.find("ramp1");
  EXPECT_EQ(r1.end_m, 100);
  EXPECT_DOUBLE_EQ(r1.lane_speed_mps[0], 16.7);
  const EdgeSpan& r2 = *n.find("ramp2");
  EXPECT_EQ(r2.end_m, 200);
  EXPECT_DOUBLE_EQ(r2.lane_speed_mps[0], 22.2);  // v_max(100) = 22.2 < v_max(200)
  const EdgeSpan& m0 = *n.find("merge0");
  EXPECT_EQ(m0.start_m, 200);
  EXPECT_EQ(m0.end_m, 400);
  EXPECT_EQ(m0.lanes, 3);
  EXPECT_EQ(m0.lane_offset, 0);
  EXPECT_NEAR(m0.lane_speed_mps[0], 22.2 + (27.78 - 22.2) * 100.0 / 300.0, 1e-12);
  EXPECT_EQ(m0.lane_speed_mps[1], 27.78);
  const EdgeSpan& m1 = *n.find("merge1");
  EXPECT_EQ(m1.end_m, 550);
  EXPECT_EQ(n.find("main_in")->lanes, 2);
  EXPECT_EQ(n.find("main_in")->lane_offset, 1);
  EXPECT_EQ(n.find("main_out")->start_m, 550);
  EXPECT_EQ(n.find("main_out")->end_m, 1150);
}

TEST(RoadNetwork, ConnectionsDropTheAccelerationLane) {
  const sumo::PlainXml x = sumo::plain_xml(sumo::make_network(geometry()));
  const std::string& c = x.connections;
  auto has = [&](const std::string& s) { return c.find(s) != std::string::npos; };
  EXPECT_TRUE(has(R"(from="main_in" to="merge0" fromLane="0" toLane="1")"));
  EXPECT_TRUE(has(R"(from="main_in" to="merge0" fromLane="1" toLane="2")"));
  EXPECT_TRUE(has(R"(from="ramp2" to="merge0" fromLane="0" toLane="0")"));
  EXPECT_TRUE(has(R"(from="merge0" to="merge1" fromLane="0" toLane="0")"));
  EXPECT_TRUE(has(R"(from="merge1" to="main_out" fromLane="1" toLane="0")"));
  EXPECT_TRUE(has(R"(from="merge1" to="main_out" fromLane="2" toLane="1")"));
  EXPECT_FALSE(has(R"(from="merge1" to="main_out" fromLane="0")"));
  // Each connection once although both routes pass merge0 -> merge1 -> main_out.
  EXPECT_EQ(c.find(R"(from="merge1" to="main_out" fromLane="1")"), c.rfind(R"(from="merge1" to="main_out" fromLane="1")"));
  EXPECT_NE(x.edges.find(R"(<edge id="merge0" from="main_200.000000" to="main_400.000000" numLanes="3" priority="3" length="200.000000" speed="27.780000">)"), std::string::npos);
}

TEST(RoadNetwork, RefusesARoadItCannotLayOut) {
  sumo::RoadGeometry g = geometry();
  g.lane_end_m = g.merge_start_m;
  EXPECT_THROW(sumo::make_network(g), std::invalid_argument);
  g = geometry();
  g.ramp_start_m = 300;
  EXPECT_THROW(sumo::make_network(g), std::invalid_argument);
  g = geometry();
  g.main_lanes = 0;
  EXPECT_THROW(sumo::make_network(g), std::invalid_argument);
}

TEST(RoadNetwork, ContentHashIsFnv1a) {
  // Reference values of 64-bit FNV-1a.
  EXPECT_EQ(sumo::content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(sumo::content_hash("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(sumo::content_hash("foobar"), "85944171f73967e8");
}

TEST(RoadNetwork, NetconvertMakesTheLanesWithTheirLengthsAndCachesThem) {
  MERGE_REQUIRE_SUMO();
  const sumo::Network n = sumo::make_network(geometry());
  const auto dir = sumo_test::cache_dir() / "network-test";
  std::filesystem::remove_all(dir);
  const sumo::BuiltNetwork b = sumo::build_network(n, dir);
  EXPECT_FALSE(b.from_cache);
  const auto lanes = net_lanes(b.net_file);
  for (const EdgeSpan& e : n.edges)
    for (int k = 0; k < e.lanes; ++k) {
      const std::string id = e.id + "_" + std::to_string(k);
      ASSERT_TRUE(lanes.count(id)) << id;
      EXPECT_NEAR(lanes.at(id).length_m, e.length_m(), 1e-6) << id;
      EXPECT_NEAR(lanes.at(id).speed_mps, e.lane_speed_mps[static_cast<std::size_t>(k)], 1e-6) << id;
    }
  EXPECT_EQ(lanes.size(), 3u + 2u + 3u + 3u + 2u);  // ramp0..2, main_in, merge0, merge1, main_out
  EXPECT_FALSE(lanes.count("merge0_3"));
  EXPECT_TRUE(lanes.at("merge0_0").acceleration);  // netconvert sees the on-ramp's lane
  EXPECT_FALSE(lanes.at("merge0_1").acceleration);
  // No internal junction lanes: l = edge start + lane position holds across edges.
  for (const auto& [id, l] : lanes) EXPECT_NE(id.front(), ':') << id;
  // The acceleration lane has no successor in the converted network.
  const std::string text = read(b.net_file);
  EXPECT_EQ(text.find(R"(<connection from="merge1" to="main_out" fromLane="0")"), std::string::npos);
  EXPECT_NE(text.find(R"(<connection from="merge1" to="main_out" fromLane="1" toLane="0")"), std::string::npos);
  const sumo::BuiltNetwork again = sumo::build_network(n, dir);
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.net_file, b.net_file);
  sumo::RoadGeometry g = geometry();
  g.lane_end_m = 560;
  EXPECT_NE(sumo::build_network(sumo::make_network(g), dir).hash, b.hash);
}

TEST(RoadNetwork, NetconvertFailureIsAClearError) {
  sumo::NetconvertOptions o;
  o.program = "/bin/false";
  try {
    sumo::build_network(sumo::make_network(geometry()), sumo_test::cache_dir() / "network-fail", o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/bin/false failed (exited with status 1)"), std::string::npos) << e.what();
  }
  o.program = "/nonexistent/netconvert";
  EXPECT_THROW(sumo::build_network(sumo::make_network(geometry()), sumo_test::cache_dir() / "network-fail", o),
               std::runtime_error);
}
