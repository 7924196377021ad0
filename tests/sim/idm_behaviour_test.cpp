// The IDM against hand-computed values of the published formula, and the vehicle behaviours
// against constant-acceleration kinematics.
#include <gtest/gtest.h>

#include <cmath>

#include "merge/sim/behaviour.hpp"
#include "merge/sim/idm_planner.hpp"

using namespace merge;

TEST(Idm, FreeRoadMatchesFormula) {
  scenario::IdmParams p;  // a 0.73, b 1.67, T 1.6, s0 2, delta 4
  // v = 20, v0 = 25: a * (1 - 0.8^4) = 0.73 * 0.5904 = 0.430992
  EXPECT_NEAR(sim::idm_acceleration(p, 20.0, 25.0, false), 0.430992, 1e-12);
  EXPECT_NEAR(sim::idm_acceleration(p, 25.0, 25.0, false), 0.0, 1e-15);
  EXPECT_NEAR(sim::idm_acceleration(p, 0.0, 25.0, false), 0.73, 1e-15);
}

TEST(Idm, FollowingMatchesFormula) {
  scenario::IdmParams p;
  // v = 20, v0 = 25, gap 30, leader 18: dv = 2
  // s* = 2 + 20*1.6 + 20*2/(2*sqrt(0.73*1.67)) = 34 + 40/(2*1.104121) = 34 + 18.114
  const double sq = std::sqrt(0.73 * 1.67);
  const double s_star = 2.0 + 32.0 + 40.0 / (2.0 * sq);
  const double expect = 0.73 * (1.0 - std::pow(0.8, 4) - (s_star / 30.0) * (s_star / 30.0));
  EXPECT_NEAR(sim::idm_acceleration(p, 20.0, 25.0, true, 30.0, 18.0), expect, 1e-12);
  EXPECT_NEAR(expect, -1.7719, 1e-3);  // by hand: s* = 52.114, 0.73 * (1 - 0.4096 - 3.0176)
  // A faster leader: the dynamic term is clipped at 0 (s* >= s0 + v*T).
  const double s2 = 2.0 + std::max(0.0, 32.0 + 20.0 * -10.0 / (2.0 * sq));
  EXPECT_NEAR(sim::idm_acceleration(p, 20.0, 25.0, true, 30.0, 30.0),
              0.73 * (1.0 - std::pow(0.8, 4) - (s2 / 30.0) * (s2 / 30.0)), 1e-12);
}

TEST(Idm, DecideLeaderAndLaneEnd) {
  scenario::IdmParams p;
  std::vector<sim::MeasuredVehicle> v{{100.0, 20.0, 5.0}, {40.0, 20.0, 5.0}, {-10.0, 30.0, 5.0}};
  // Leader: the nearest vehicle ahead (front at 40); the one behind is ignored.
  const auto d = sim::idm_decide(p, 0.0, 20.0, 25.0, v, true, 1000.0);
  EXPECT_EQ(d.leader, 1);
  EXPECT_NEAR(d.a_mps2, sim::idm_acceleration(p, 20.0, 25.0, true, 35.0, 20.0), 1e-12);
  // Unmerged, the lane end 50 m ahead is a standing obstacle and wins.
  const auto e = sim::idm_decide(p, 0.0, 20.0, 25.0, {}, false, 50.0);
  EXPECT_TRUE(e.lane_end_limits);
  EXPECT_EQ(e.leader, -1);
  EXPECT_DOUBLE_EQ(e.a_mps2, std::max(-p.max_decel_mps2,
                                      sim::idm_acceleration(p, 20.0, 25.0, true, 50.0, 0.0)));
  // Clamped to [-max_decel, max_accel].
  const auto f = sim::idm_decide(p, 0.0, 30.0, 25.0, {{3.0, 0.0, 5.0}}, true, 1000.0);
  EXPECT_DOUBLE_EQ(f.a_mps2, -p.max_decel_mps2);
}

TEST(Behaviour, ConstantSpeed) {
  scenario::Behaviour b;
  sim::VehicleMotion m(10.0, 22.0, b);
  const auto s = m.at(3.5);
  EXPECT_DOUBLE_EQ(s.l_m, 10.0 + 22.0 * 3.5);
  EXPECT_DOUBLE_EQ(s.v_mps, 22.0);
  EXPECT_DOUBLE_EQ(s.a_mps2, 0.0);
}

TEST(Behaviour, ScriptedChangesFollowKinematics) {
  scenario::Behaviour b;
  b.kind = scenario::BehaviourKind::kScripted;
  b.changes = {{1.0, 26.0, 2.0}, {10.0, 10.0, 4.0}};
  sim::VehicleMotion m(0.0, 20.0, b);
  // 0..1 s constant 20; 1..4 s accelerating at 2 to 26; then 26 until 10 s; braking at 4 to 10
  // (4 s), then 10.
  EXPECT_NEAR(m.at(1.0).l_m, 20.0, 1e-12);
  EXPECT_NEAR(m.at(2.5).v_mps, 23.0, 1e-12);
  EXPECT_NEAR(m.at(2.5).l_m, 20.0 + 20.0 * 1.5 + 0.5 * 2.0 * 1.5 * 1.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.at(2.5).a_mps2, 2.0);
  const double l4 = 20.0 + 20.0 * 3.0 + 0.5 * 2.0 * 9.0;  // 89
  EXPECT_NEAR(m.at(4.0).l_m, l4, 1e-12);
  EXPECT_NEAR(m.at(7.0).l_m, l4 + 26.0 * 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.at(7.0).a_mps2, 0.0);
  const double l10 = l4 + 26.0 * 6.0;
  EXPECT_NEAR(m.at(12.0).v_mps, 18.0, 1e-12);
  EXPECT_NEAR(m.at(12.0).l_m, l10 + 26.0 * 2.0 - 0.5 * 4.0 * 4.0, 1e-12);
  EXPECT_NEAR(m.at(20.0).v_mps, 10.0, 1e-12);
  EXPECT_NEAR(m.at(20.0).l_m, l10 + 26.0 * 4.0 - 0.5 * 4.0 * 16.0 + 10.0 * 6.0, 1e-9);
}

TEST(Behaviour, ChangeInterruptedByNextChange) {
  scenario::Behaviour b;
  b.kind = scenario::BehaviourKind::kScripted;
  b.changes = {{0.0, 30.0, 1.0}, {2.0, 10.0, 2.0}};  // 20 -> 22 by 2 s, then brakes from 22
  sim::VehicleMotion m(0.0, 20.0, b);
  EXPECT_NEAR(m.at(2.0).v_mps, 22.0, 1e-12);
  EXPECT_NEAR(m.at(3.0).v_mps, 20.0, 1e-12);
  EXPECT_NEAR(m.at(3.0).l_m, 42.0 + 22.0 - 1.0, 1e-12);
  EXPECT_NEAR(m.at(100.0).v_mps, 10.0, 1e-12);
}
