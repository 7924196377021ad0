#include "merge/sumo/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace merge::sumo {

SimWorld::SimWorld(const scenario::Scenario& s, EgoDriver driver, sumo::World* worker,
                   const EpisodeFiles& files, WorldOptions options)
    : episode_(make_episode(s, s.traffic, driver, files)),
      options_(std::move(options)),
      world_(worker),
      period_s_(s.planner.control_period_s),
      steps_per_period_(std::max(1, static_cast<int>(std::lround(period_s_ / s.traffic.step_s)))) {
  initial_a_mps2_ = s.ego.a_mps2;
  if (!s.vehicles.empty()) flow_zones_ = s.vehicles.front().zones;
  for (const auto& v : s.vehicles) listed_[v.id] = v;
}

sim::Observation SimWorld::start() {
  if (!world_) {
    own_ = std::make_unique<sumo::World>(options_);
    world_ = own_.get();
  }
  vehicles_.clear();
  index_.clear();
  last_ = world_->load(episode_);
  return observe(last_, initial_a_mps2_);
}

sim::Observation SimWorld::advance(const sim::EgoMotion& m) {
  const VehicleState x0 = last_.ego;
  const double a0 = ego_a_mps2_;
  const double j = (m.next.a_mps2 - a0) / period_s_;
  const double dt = period_s_ / steps_per_period_;
  std::vector<Collision> collisions;
  bool stopped = false;
  for (int i = 1; i <= steps_per_period_; ++i) {
    const double t = i * dt;
    const double speed = i == steps_per_period_
                             ? m.next.v_mps
                             : std::max(0.0, x0.v_mps + a0 * t + 0.5 * j * t * t);
    last_ = world_->step({speed, m.change_lane && i == 1 && x0.lane == 0});
    collisions.insert(collisions.end(), last_.collisions.begin(), last_.collisions.end());
    stopped = stopped || last_.ego_stopped_at_lane_end;
    if (!last_.ego_present) break;
  }
  last_.collisions = std::move(collisions);
  last_.ego_stopped_at_lane_end = stopped;
  return observe(last_, m.next.a_mps2);
}

int SimWorld::index_of(const VehicleState& v) {
  const auto [it, added] = index_.emplace(v.id, static_cast<int>(vehicles_.size()));
  if (added) {
    scenario::Vehicle d;
    if (const auto l = listed_.find(v.id); l != listed_.end()) d = l->second;
    else d.zones = flow_zones_;
    d.id = v.id;
    d.l_m = v.l_m;
    d.v_mps = v.v_mps;
    d.length_m = v.length_m;
    if (d.label.empty()) d.label = "sumo";
    vehicles_.push_back(std::move(d));
  }
  return it->second;
}

sim::Observation SimWorld::observe(const WorldState& w, double commanded_a_mps2) {
  sim::Observation o;
  if (w.ego_present) {
    ego_a_mps2_ = drives_ego() ? w.ego.a_mps2 : commanded_a_mps2;
    ego_ = {ego_a_mps2_, w.ego.v_mps, w.ego.l_m};
  }
  o.ego = ego_;
  o.ego_left = !w.ego_present;
  o.ego_changed_lane = w.ego_present && w.ego.lane >= 1;
  o.stopped_at_lane_end = w.ego_stopped_at_lane_end;
  // The target lane, or the lane SUMO's driver moved the ego to after it.
  const int lane = std::max(1, w.ego_present ? w.ego.lane : 1);
  std::vector<std::pair<int, sim::VehicleSample>> seen;
  for (const VehicleState& v : w.vehicles) {
    const auto with_ego = [&](const Collision& c) {
      return (c.collider == v.id && c.victim == w.ego.id) ||
             (c.victim == v.id && c.collider == w.ego.id);
    };
    const bool other = std::any_of(w.collisions.begin(), w.collisions.end(), with_ego);
    const bool sensed = v.lane == lane && std::abs(v.l_m - ego_.l_m) <= kSensingRangeM;
    if (!sensed && !other) continue;
    const int i = index_of(v);
    seen.push_back({i, {v.l_m, v.v_mps, v.a_mps2}});
    if (other && o.collision_with < 0) o.collision_with = i;
  }
  o.vehicles.assign(vehicles_.size(), sim::absent_sample());
  for (const auto& [i, sample] : seen) o.vehicles[static_cast<std::size_t>(i)] = sample;
  return o;
}

}  // namespace merge::sumo
