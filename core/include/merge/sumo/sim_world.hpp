#pragma once
// The closed loop's world (merge/sim/world.hpp) run by SUMO (docs/sumo.md, "The closed loop"):
// one episode of the scenario and its traffic block in a World (child process).
//
// - The vehicles the planners see: every vehicle on the target lane (road lane 1; for SUMO's
//   driver, which may change lanes again after the merge, the ego's lane once it has left the
//   acceleration lane) whose front is within kSensingRangeM of the ego's, ahead or behind. A
//   vehicle appears in vehicles() the first time it is seen and keeps its index; at a step where
//   it is not seen (not yet inserted, out of range, on another lane, gone downstream) its sample
//   is absent (NaN).
// - The ego driven from outside: each SUMO step of the period gets the speed the commanded
//   constant-jerk motion has at its end; the merge is changeLane at that step. The measured ego
//   is SUMO's speed and position with the commanded acceleration.
// - SUMO's own driver (EgoDriver::kSumo): the ego is measured entirely from SUMO; its change to
//   the target lane is the merge.
// - SUMO's collisions involving the ego and its wall at the lane end are reported.
//
// Deliberately not kept: the scripted behaviours of listed vehicles (SUMO drives them).
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/world.hpp"
#include "merge/sumo/episode.hpp"
#include "merge/sumo/world.hpp"

namespace merge::sumo {

/// [m] how far ahead of and behind the ego's front the planners see target-lane vehicles.
inline constexpr double kSensingRangeM = 300.0;

class SimWorld final : public sim::World {
 public:
  /// The episode of `s` with its traffic block (s.traffic); the files are built here (throws
  /// what make_episode throws). start() loads it into `worker` (a World that may have run other
  /// episodes: SUMO reloads cleanly), or into a worker of its own started then (WorldError).
  SimWorld(const scenario::Scenario& s, EgoDriver driver, sumo::World* worker = nullptr,
           const EpisodeFiles& files = {}, WorldOptions options = {});

  sim::Observation start() override;
  sim::Observation advance(const sim::EgoMotion& m) override;
  const std::vector<scenario::Vehicle>& vehicles() const override { return vehicles_; }
  bool drives_ego() const override { return episode_.driver == EgoDriver::kSumo; }

 private:
  sim::Observation observe(const WorldState& w, double commanded_a_mps2);
  int index_of(const VehicleState& v);

  Episode episode_;
  WorldOptions options_;
  std::unique_ptr<sumo::World> own_;
  sumo::World* world_ = nullptr;
  double period_s_;
  int steps_per_period_;
  scenario::ZoneSpec flow_zones_;  // the zones of vehicles the scenario does not list
  std::map<std::string, scenario::Vehicle> listed_;
  std::vector<scenario::Vehicle> vehicles_;
  std::map<std::string, int> index_;
  WorldState last_;
  sim::EgoKinematics ego_;        // the last measured ego
  double initial_a_mps2_ = 0;     // the scenario's ego acceleration at t = 0
  double ego_a_mps2_ = 0;         // its acceleration (commanded, or SUMO's for its own driver)
};

}  // namespace merge::sumo
