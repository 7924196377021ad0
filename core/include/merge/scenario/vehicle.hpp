#pragma once
// A target-lane vehicle of a scenario: where it starts, how long it is, how large its zones are
// and how it drives (its behaviour). Plain data; the kinematics live in merge/sim/behaviour.hpp.
#include <string>
#include <vector>

#include "merge/scenario/zones.hpp"

namespace merge::scenario {

/// One scripted speed change: from time t_s on, the vehicle changes its speed towards v_mps with
/// constant acceleration of magnitude a_mps2, then holds v_mps (until the next change).
struct SpeedChange {
  double t_s = 0.0;     // [s] when the change starts (simulation time), >= 0
  double v_mps = 0.0;   // [m/s] the speed to reach, >= 0
  double a_mps2 = 1.0;  // [m/s^2] magnitude of the acceleration used to reach it, > 0
};

enum class BehaviourKind {
  kConstantSpeed,  // keeps its initial speed for ever
  kScripted,       // follows `changes` (sorted by time, strictly increasing)
};

/// How a vehicle drives. The planner never sees this: it predicts every vehicle at constant speed.
struct Behaviour {
  BehaviourKind kind = BehaviourKind::kConstantSpeed;
  std::vector<SpeedChange> changes;  // kScripted only; empty for kConstantSpeed
};

/// A vehicle in the target lane. Positions are front bumpers on the common longitudinal axis.
struct Vehicle {
  std::string id;           // unique, non-empty identifier ("v1")
  std::string label;        // free text shown in plots and tables ("lead", "hinderer")
  double l_m = 0.0;         // [m] initial front-bumper position
  double v_mps = 22.2;      // [m/s] initial speed, >= 0
  double length_m = 5.0;    // [m] vehicle length, > 0
  ZoneSpec zones;           // the four zone bounds around it
  Behaviour behaviour;      // how it drives
};

}  // namespace merge::scenario
