// The pieces of the safety layer against hand-computed cases and the equations of motion: the
// RSS distance, the merge rule, the bounded prediction, the speed-change continuation, the
// verification of a committed motion and the surrogate safety measures.
#include <gtest/gtest.h>

#include <cmath>

#include "merge/sim/committed_plan.hpp"
#include "merge/sim/merge_rule.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/prediction.hpp"
#include "merge/sim/rss.hpp"

using namespace merge;

namespace {

scenario::Scenario road_with(std::vector<scenario::Vehicle> vehicles) {
  scenario::Scenario s;
  s.road = {100.0, 150.0, 400.0, 25.0};
  s.ego = {0.0, 20.0, 0.0, 5.0};
  s.vehicles = std::move(vehicles);
  return s;
}

scenario::Vehicle car(const char* id, double l, double v) {
  scenario::Vehicle c;
  c.id = id;
  c.l_m = l;
  c.v_mps = v;
  c.zones.offsets = {-35.0, -15.0, 15.0, 35.0};
  return c;
}

}  // namespace

TEST(Rss, SafeDistanceByHand) {
  const scenario::RssParams p;  // rho 0.5, a_acc 1, b_min 5, b_max 6
  // Equal speeds of 22.22 m/s: 11.11 + 0.125 + 22.72^2/10 - 22.22^2/12.
  const double v = 22.22;
  EXPECT_NEAR(sim::rss_safe_distance_m(p, v, v),
              v * 0.5 + 0.125 + (v + 0.5) * (v + 0.5) / 10.0 - v * v / 12.0, 1e-12);
  // A follower at 25 m/s behind an ego at 7 m/s: 12.5 + 0.125 + 65.025 - 4.083.
  EXPECT_NEAR(sim::rss_safe_distance_m(p, 25.0, 7.0), 73.5667, 1e-3);
  // A slow rear vehicle behind a fast front one: floored at 0.
  EXPECT_EQ(sim::rss_safe_distance_m(p, 0.0, 30.0), 0.0);
  // Stricter parameters give longer distances.
  scenario::RssParams strict = p;
  strict.response_time_s = 1.0;
  EXPECT_GT(sim::rss_safe_distance_m(strict, 20.0, 20.0), sim::rss_safe_distance_m(p, 20.0, 20.0));
}

TEST(MergeRule, NeedsTheGapAndTheRssDistanceOnBothSides) {
  // A leader 60 m ahead and a follower 60 m behind the ego at 150 m (merge_by), all at 20 m/s.
  auto s = road_with({car("lead", 210.0, 20.0), car("follow", 90.0, 20.0)});
  const std::vector<sim::VehicleSample> at{{210.0, 20.0, 0.0}, {90.0, 20.0, 0.0}};
  const auto m = sim::measured(s, at);
  EXPECT_TRUE(sim::merge_allowed(s, 150.0, 20.0, m, 0.0));
  EXPECT_FALSE(sim::merge_allowed(s, 99.0, 20.0, m, 0.0));   // before the section
  EXPECT_FALSE(sim::merge_allowed(s, 400.0, 20.0, m, 0.0));  // at the lane end
  // Standing still at 150 m: the follower at 20 m/s needs rss(20, 0) = 10.125 + 42.025 = 52.2 m,
  // but the gap is 150 - 5 - 90 = 55 m: accepted; 10 m closer it is not.
  EXPECT_TRUE(sim::merge_allowed(s, 150.0, 0.0, m, 0.0));
  const auto closer = sim::measured(s, {{210.0, 20.0, 0.0}, {100.0, 20.0, 0.0}});
  EXPECT_FALSE(sim::merge_allowed(s, 150.0, 0.0, closer, 0.0));
  // Inside the follower's caution zone before merge_by: refused; past merge_by the prohibited
  // zone is what counts (caution accepted).
  const auto near = sim::measured(s, {{300.0, 20.0, 0.0}, {130.0, 20.0, 0.0}});
  s.road.merge_by_m = 200.0;
  EXPECT_FALSE(sim::merge_allowed(s, 160.0, 28.0, near, 0.0));  // 30 m ahead of it: its caution
  s.road.merge_by_m = 155.0;
  EXPECT_TRUE(sim::merge_allowed(s, 160.0, 28.0, near, 0.0));   // rss(20, 28) = 0: 25 m suffice
}

TEST(Prediction, BoundedIntervalsFollowTheEquationsOfMotion) {
  auto s = road_with({car("v", 50.0, 10.0)});
  s.planner.prediction.kind = scenario::PredictionKind::kBoundedAcceleration;
  s.planner.prediction.accel_mps2 = 1.0;
  s.planner.prediction.decel_mps2 = 2.0;
  const auto p = sim::predict(s, {{50.0, 10.0, 0.0}}).front();
  // Braking at 2 m/s^2 stops after 5 s, 25 m on; accelerating at 1 m/s^2 reaches v_cap 35 m/s
  // after 25 s (beyond the 10 s horizon, where the interval freezes).
  EXPECT_NEAR(p.lo_m(2.0), 50.0 + 20.0 - 4.0, 1e-12);
  EXPECT_NEAR(p.lo_m(6.0), 75.0, 1e-12);
  EXPECT_NEAR(p.hi_m(4.0), 50.0 + 40.0 + 8.0, 1e-12);
  EXPECT_NEAR(p.hi_m(10.0), 50.0 + 100.0 + 50.0, 1e-12);
  // Beyond the horizon the width is kept and the interval moves at the measured speed.
  EXPECT_NEAR(p.hi_m(12.0) - p.lo_m(12.0), p.hi_m(10.0) - p.lo_m(10.0), 1e-9);
  EXPECT_NEAR(p.lo_m(12.0) - p.lo_m(10.0), 20.0, 1e-9);
  // The constant-speed prediction is a point; the planner's zone holds the bodies' overlap.
  s.vehicles[0].zones.offsets = {-3.0, -2.0, 2.0, 3.0};
  s.planner.prediction = {};
  const auto c = sim::predict(s, {{50.0, 10.0, 0.0}}).front();
  EXPECT_EQ(c.lo_m(3.0), c.hi_m(3.0));
  EXPECT_LE(c.offsets.pr_m, -s.vehicles[0].length_m);
  EXPECT_GE(c.offsets.pf_m, s.ego.length_m);
}

TEST(CommittedMotion, SpeedChangeReachesItsTargetWithinTheLimits) {
  auto s = road_with({});
  const auto& lat = s.planner.lattice;
  sim::CommittedMotion c;
  c.continuation = sim::Continuation::speed(10.0, 1.0);
  sim::EgoKinematics x{0.0, 20.0, 0.0};
  for (long k = 0; k < 200; ++k) {
    const sim::EgoKinematics n = sim::motion_step(c, x, k, 0.1, lat);
    EXPECT_LE(std::abs(n.a_mps2), 1.0 + 1e-9);
    EXPECT_LE(std::abs(n.a_mps2 - x.a_mps2), lat.j_max_mps3 * 0.1 + 1e-9);  // jerk limit
    x = n;
  }
  EXPECT_NEAR(x.v_mps, 10.0, 1e-6);
  EXPECT_NEAR(x.a_mps2, 0.0, 1e-9);
}

TEST(CommittedMotion, VerificationSeesZonesTheLaneEndAndTheMerge) {
  // A vehicle at 20 m/s whose zone [p - 15, p + 15] is ahead of an ego at 20 m/s: holding the
  // speed keeps the ego 40 m behind it, which verifies; an ego at 25 m/s catches up.
  auto s = road_with({car("v", 160.0, 20.0)});
  s.sim.duration_s = 20.0;
  const auto pred = sim::predict(s, {{160.0, 20.0, 0.0}});
  sim::CommittedMotion hold;
  EXPECT_TRUE(sim::verify(s, hold, 0, {0.0, 20.0, 105.0}, false, pred, 200).ok);
  const auto fast = sim::verify(s, hold, 0, {0.0, 25.0, 105.0}, false, pred, 200);
  EXPECT_FALSE(fast.ok);
  // 25 t = 40 - 15 + ... : the ego at 105 + 25 t reaches the zone's rear 145 + 20 t at t = 8 s.
  EXPECT_NEAR(static_cast<double>(fast.failed_at) * 0.1, 8.0, 0.11);
  // No vehicles, unmerged, ego in the section: the merge rule merges it at once, so the lane end
  // does not matter.
  auto empty = road_with({});
  empty.sim.duration_s = 20.0;
  EXPECT_TRUE(sim::verify(empty, hold, 0, {0.0, 20.0, 160.0}, false, {}, 200).ok);
  // A blocking vehicle level with the ego forever: no merge, and the lane end is reached.
  auto level = road_with({car("v", 50.0, 20.0)});
  level.sim.duration_s = 20.0;
  level.vehicles[0].zones.offsets = {-60.0, -0.5, 0.5, 60.0};
  const auto lp = sim::predict(level, {{50.0, 20.0, 0.0}});
  EXPECT_FALSE(sim::verify(level, hold, 0, {0.0, 20.0, 50.0}, false, lp, 200).ok);
}

TEST(Metrics, SurrogateSafetyMeasuresByHand) {
  auto s = road_with({car("lead", 0, 0), car("follow", 0, 0)});
  sim::Run run;
  auto step = [](double t, double v, double l, bool merged, std::vector<sim::VehicleSample> vs) {
    sim::StepRecord r;
    r.t_s = t, r.v_mps = v, r.l_m = l, r.merged = merged, r.vehicles = std::move(vs);
    r.planned = true;
    return r;
  };
  // Merged at t = 0 with a leader 30 m ahead (bumper gap 25 m) at 15 m/s and a follower 20 m
  // behind (gap 15 m) at 25 m/s; the ego at 20 m/s.
  run.steps.push_back(step(0.0, 20.0, 200.0, true, {{230.0, 15.0, 0}, {180.0, 25.0, 0}}));
  // Then the follower hits the ego: its front at 198 is inside the ego's body [195, 200].
  run.steps.push_back(step(1.0, 20.0, 220.0, true, {{245.0, 15.0, 0}, {218.0, 25.0, 0}}));
  run.steps.back().collision_with = 1;
  run.merge = {true, false, 0, 0.0, 200.0};
  run.end = sim::EndReason::kCollision;
  const sim::Metrics m = sim::compute_metrics(run, s);
  const sim::SafetyMeasures& q = m.safety;
  // TTC: to the leader 25 / 5 = 5 s, from the follower 15 / 5 = 3 s; then 20 / 5 and
  // (220 - 5 - 218) < 0: overlapping, no TTC. The smallest: 3 s.
  EXPECT_DOUBLE_EQ(q.min_ttc_s, 3.0);
  // DRAC of the follower: 5^2 / (2 * 15).
  EXPECT_DOUBLE_EQ(q.max_drac_mps2, 25.0 / 30.0);
  // RSS margins, smallest over the steps: to the leader 20 m (second step) - rss(20, 15), from
  // the follower -3 m (overlap) - rss(25, 20).
  EXPECT_NEAR(q.min_rss_margin_front_m, 20.0 - sim::rss_safe_distance_m(s.merge_rule.rss, 20, 15), 1e-12);
  EXPECT_NEAR(q.min_rss_margin_rear_m, -3.0 - sim::rss_safe_distance_m(s.merge_rule.rss, 25, 20), 1e-12);
  EXPECT_TRUE(q.collision);
  EXPECT_EQ(q.collision_id, "follow");
  EXPECT_FALSE(q.ego_at_fault);  // it ran into the ego
  EXPECT_TRUE(q.unsafe);
}
