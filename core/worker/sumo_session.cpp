#include "sumo_session.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace merge::sumo::worker {

using namespace libsumo;

namespace {
/// A double as text that reads back to the same double (std::to_string keeps 6 decimals).
std::string exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
}  // namespace

SumoSession::~SumoSession() {
  if (started_) {
    try {
      Simulation::close();
    } catch (...) {
    }
  }
}

void SumoSession::require_started() const {
  if (!started_) throw std::runtime_error("no simulation: send Start first");
}

protocol::Snapshot SumoSession::start(const protocol::StartRequest& r) {
  // load() starts a simulation, or replaces the running one (cheaply), with these options.
  Simulation::load(r.sumo_args);
  started_ = true;
  return snapshot();
}

protocol::Snapshot SumoSession::advance(int steps) {
  require_started();
  for (int k = 0; k < steps; ++k) Simulation::step();
  return snapshot();
}

protocol::Snapshot SumoSession::insert(const protocol::InsertRequest& r) {
  require_started();
  const std::vector<std::string> present = Vehicle::getIDList();
  for (const auto& id : r.remove)
    if (std::find(present.begin(), present.end(), id) != present.end()) Vehicle::remove(id);
  for (const auto& p : r.add) {
    const std::string route = "route_" + p.id;
    Route::add(route, p.edges);
    Vehicle::add(p.id, route, p.type_id, "now", std::to_string(p.lane), exact(p.pos_m), exact(p.speed_mps));
    if (p.max_speed_mps > 0) Vehicle::setMaxSpeed(p.id, p.max_speed_mps);
    if (p.length_m > 0) Vehicle::setLength(p.id, p.length_m);
  }
  Simulation::step();
  const std::vector<std::string> now = Vehicle::getIDList();
  for (const auto& p : r.add) {
    if (std::find(now.begin(), now.end(), p.id) == now.end())
      throw std::runtime_error("vehicle " + p.id + " could not be inserted on " + p.edges.front() +
                               " lane " + std::to_string(p.lane) + " at " +
                               std::to_string(p.pos_m) + " m (no safe place there)");
    if (p.external) {
      Vehicle::setSpeedMode(p.id, 0);
      Vehicle::setLaneChangeMode(p.id, 0);
    }
  }
  return snapshot();
}

protocol::Snapshot SumoSession::step(const protocol::StepRequest& r) {
  require_started();
  if (!r.ego_id.empty()) {
    if (r.set_speed) Vehicle::setSpeed(r.ego_id, r.speed_mps);
    if (r.change_lane >= 0) Vehicle::changeLane(r.ego_id, r.change_lane, r.lane_change_duration_s);
    if (!r.yield_id.empty())
      Vehicle::openGap(r.yield_id, r.yield_time_gap_s, r.yield_space_gap_m, r.yield_duration_s,
                       1.0, r.yield_max_decel_mps2, r.ego_id);
  }
  Simulation::step();
  return snapshot();
}

protocol::Snapshot SumoSession::snapshot() const {
  protocol::Snapshot s;
  s.t_s = Simulation::getTime();
  for (const auto& id : Vehicle::getIDList()) {
    protocol::RawVehicle v;
    v.id = id;
    v.edge = Vehicle::getRoadID(id);
    v.lane = Vehicle::getLaneIndex(id);
    v.pos_m = Vehicle::getLanePosition(id);
    v.speed_mps = Vehicle::getSpeed(id);
    v.accel_mps2 = Vehicle::getAcceleration(id);
    v.length_m = Vehicle::getLength(id);
    s.vehicles.push_back(std::move(v));
  }
  for (const auto& c : Simulation::getCollisions())
    s.collisions.push_back({c.collider, c.victim, c.type, c.lane, c.pos});
  return s;
}

}  // namespace merge::sumo::worker
