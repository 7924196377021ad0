#include <gtest/gtest.h>
#include <cstdio>
#include "merge/sumo/world.hpp"
#include "sumo_test_util.hpp"
using namespace merge;
TEST(ZzDebug, Insert) {
  scenario::Scenario s = sumo_test::paper_scenario(1);
  auto t = sumo_test::sumo_traffic(2400, 1);
  sumo::Episode e = sumo::make_episode(s, t, sumo::EgoDriver::kExternal, sumo_test::files());
  e.vehicles.clear();
  sumo::World w;
  auto st = w.load(e);
  for (auto& v : st.vehicles) if (std::abs(v.l_m - 50) < 100) std::printf(" %s lane %d l %.2f v %.2f a %.2f\n", v.id.c_str(), v.lane, v.l_m, v.v_mps, v.a_mps2);
  for (double l : {30.0, 40.0, 50.0, 60.0, 70.0, 100.0}) for (double v : {15.0, 20.0, 22.2, 25.0}) {
    sumo::Episode f = sumo::make_episode(s, t, sumo::EgoDriver::kExternal, sumo_test::files());
    f.vehicles.resize(1); f.vehicles[0].l_m = l; f.vehicles[0].v_mps = v; f.clear_gap_m = 300;
    try { w.load(f); std::printf("l %g v %g ok\n", l, v); } catch (const std::exception& x) { std::printf("l %g v %g FAIL\n", l, v); }
  }
}
