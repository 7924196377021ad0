#pragma once
// A world that replays the traffic of a recorded run (docs/simulation.md, "Replaying a run"):
// the other vehicles take exactly the samples recorded at each control step, appearing and
// disappearing as they did (a sample absent in the recording is absent in the replay), and the
// ego moves exactly as commanded, as in the internal world. It detects nothing itself (the loop
// checks the bodies, the lane end and the stop rules).
//
// The recorded vehicles do not react to the ego. Replaying a run of the internal world (whose
// vehicles never react) with the same planner gives that run again; replaying a SUMO run gives
// the traffic SUMO produced, without SUMO: for debugging a SUMO run, regression files, and timing
// a planner on the same traffic with and without SUMO (bench_sumo_loop).
#include <memory>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/sim/world.hpp"

namespace merge::sim {

/// The traffic of `recorded` (its Run::vehicles, or the scenario's when that is empty) as a
/// world for `s`, the ego starting at the scenario's initial state. The recording is copied.
/// Throws std::invalid_argument naming what does not fit: a run without steps, a run of another
/// scenario (Run::scenario_name), steps that are not every planner.control_period_s of `s`, a
/// step whose samples do not match the run's vehicles. The observation of the recording's last
/// step says it is the last (Observation::last): the loop ends there, with
/// EndReason::kRecordingEnd unless one of its own rules ends it at that step; advancing past it
/// throws std::out_of_range.
std::unique_ptr<World> replay_world(const scenario::Scenario& s, const Run& recorded);

}  // namespace merge::sim
