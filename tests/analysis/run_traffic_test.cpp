// Whose traffic the figures show: one set when every run saw the same vehicles, else each run's
// own vehicles tied to that run (reactive traffic such as SUMO's reacts to each ego differently).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analysis/figure_data_builder.hpp"

namespace {

using namespace merge;

scenario::Vehicle vehicle(const std::string& id, double l_m) {
  scenario::Vehicle v;
  v.id = id;
  v.l_m = l_m;
  v.v_mps = 20;
  v.zones.offsets = {-35, -15, 15, 35};
  return v;
}

scenario::Scenario two_vehicles() {
  scenario::Scenario s;
  s.name = "synthetic";
  s.road.merge_start_m = 200;
  s.road.merge_by_m = 250;
  s.road.lane_end_m = 550;
  s.road.target_lane_speed_limit_mps = 27.78;
  s.speed_limit = dmdp::SpeedLimit::constant(27.78);
  s.vehicles = {vehicle("v1", 50), vehicle("v2", -30)};
  return s;
}

/// A run of `steps` control periods of 0.1 s: the ego at 20 m/s from 0 m; vehicle i of
/// `start_m` at start_m[i] + 20 t + shift_m * t (a vehicle that reacts drives differently).
sim::Run run_of(sim::PlannerKind planner, int steps, const std::vector<double>& start_m,
                double shift_m_per_s) {
  sim::Run r;
  r.planner = planner;
  for (int k = 0; k < steps; ++k) {
    sim::StepRecord st;
    st.t_s = 0.1 * k;
    st.v_mps = 20;
    st.l_m = 20 * st.t_s;
    st.v_max_mps = 27.78;
    st.planned = k + 1 < steps;
    for (const double l0 : start_m)
      st.vehicles.push_back({l0 + (20 + shift_m_per_s) * st.t_s, 20 + shift_m_per_s, 0});
    r.steps.push_back(st);
  }
  return r;
}

render::FigureData figures(const scenario::Scenario& s, const std::vector<sim::Run>& runs) {
  analysis::FigureOptions o;
  o.value_map = false;
  return analysis::build_figure_data(s, runs, o);
}

TEST(FigureTraffic, IdenticalTrafficIsShownOnceFromTheLongestRun) {
  const scenario::Scenario s = two_vehicles();
  const std::vector<sim::Run> runs = {run_of(sim::PlannerKind::kDmdp, 30, {50, -30}, 0),
                                      run_of(sim::PlannerKind::kIdm, 50, {50, -30}, 0)};
  const render::FigureData d = figures(s, runs);
  ASSERT_EQ(d.vehicles.size(), 2u);
  for (const auto& v : d.vehicles) {
    EXPECT_EQ(v.run, -1) << v.id;
    EXPECT_EQ(v.t_s.size(), 50u) << v.id;  // the IDM run is longer: its samples
  }
  EXPECT_EQ(d.vehicles[0].id, "v1");
  EXPECT_EQ(d.vehicles[1].id, "v2");
  // v1 at 4.9 s: 50 + 20 * 4.9.
  EXPECT_NEAR(d.vehicles[0].l_m.back(), 148.0, 1e-9);
}

TEST(FigureTraffic, DifferentTrafficIsShownPerRunEachTiedToItsRun) {
  const scenario::Scenario s = two_vehicles();
  // The IDM run's vehicles drive 2 m/s slower: reactive traffic braking for its ego.
  const std::vector<sim::Run> runs = {run_of(sim::PlannerKind::kDmdp, 30, {50, -30}, 0),
                                      run_of(sim::PlannerKind::kIdm, 40, {50, -30}, -2)};
  const render::FigureData d = figures(s, runs);
  ASSERT_EQ(d.vehicles.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& v = d.vehicles[i];
    EXPECT_EQ(v.run, i < 2 ? 0 : 1) << i;
    EXPECT_EQ(v.id, i % 2 == 0 ? "v1" : "v2") << i;
    EXPECT_EQ(v.t_s.size(), i < 2 ? 30u : 40u) << i;
  }
  // The DMDP run's v1 at 2.9 s: 50 + 20 * 2.9; the IDM run's at 3.9 s: 50 + 18 * 3.9.
  EXPECT_NEAR(d.vehicles[0].l_m.back(), 108.0, 1e-9);
  EXPECT_NEAR(d.vehicles[2].l_m.back(), 120.2, 1e-9);
  EXPECT_NEAR(d.vehicles[3].v_mps.back(), 18.0, 1e-9);
  // Zones follow each run's own vehicle: the prohibited zone's rear bound is 15 m behind it.
  EXPECT_NEAR(d.vehicles[2].pr_m.back(), d.vehicles[2].l_m.back() - 15.0, 1e-6);
}

TEST(FigureTraffic, ARunThatSawOtherVehiclesHasItsOwnSet) {
  // SUMO: every vehicle the world showed is in Run::vehicles; the IDM run saw a third one.
  const scenario::Scenario s = two_vehicles();
  sim::Run a = run_of(sim::PlannerKind::kDmdp, 20, {50, -30}, 0);
  sim::Run b = run_of(sim::PlannerKind::kIdm, 20, {50, -30, -110}, 0);
  a.vehicles = s.vehicles;
  b.vehicles = {s.vehicles[0], s.vehicles[1], vehicle("flow0.1", -110)};
  const render::FigureData d = figures(s, {a, b});
  ASSERT_EQ(d.vehicles.size(), 5u);
  int of_dmdp = 0, of_idm = 0;
  for (const auto& v : d.vehicles) (v.run == 0 ? of_dmdp : of_idm) += 1;
  EXPECT_EQ(of_dmdp, 2);
  EXPECT_EQ(of_idm, 3);
  EXPECT_EQ(d.vehicles.back().id, "flow0.1");
  EXPECT_EQ(d.vehicles.back().run, 1);
}

}  // namespace
