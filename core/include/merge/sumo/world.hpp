#pragma once
// A SUMO simulation of one episode, in a child process (merge-studio-sumo-worker): libsumo is one
// simulation per process, not thread-safe, and may end its process on a fatal error. Every reply
// of the worker has a deadline; a worker that hangs, crashes or refuses is a WorldError naming
// what was asked and why, never a crash of the caller. The worker is stopped then and the next
// load() starts a new one.
//
// A World is used from one thread at a time (any thread, e.g. a GUI's worker thread); several
// Worlds run side by side, one process each.
#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "merge/sumo/episode.hpp"
#include "merge/sumo/protocol.hpp"

namespace merge::sumo {

class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True when this program was built with SUMO (the worker exists); else World throws.
bool built_with_sumo();

struct WorldOptions {
  /// The worker's command line; empty: $MERGE_STUDIO_SUMO_WORKER, else merge-studio-sumo-worker
  /// next to the running program, else the one of the build tree.
  std::vector<std::string> worker_command;
  double start_timeout_s = 10.0;  // [s] for the worker's greeting
  double load_timeout_s = 120.0;  // [s] for each reply of load() (SUMO's start, the warm-up)
  double step_timeout_s = 10.0;   // [s] for each step's reply
};

/// One vehicle as measured after a step.
struct VehicleState {
  std::string id;
  int lane = 1;          // road lane: 0 ramp / acceleration lane, 1 target lane, 2.. left
  double l_m = 0;        // [m] front bumper
  double v_mps = 0, a_mps2 = 0, length_m = 0;
};

/// A collision SUMO detected in the last step (collider hit victim).
struct Collision {
  std::string collider, victim, type;  // type: SUMO's ("collision", "frontal", "junction", ...)
  int lane = -1;                       // road lane (-1: a lane outside the road)
  double l_m = 0;                      // [m] where
};

struct WorldState {
  double t_s = 0;                      // [s] since the episode's t = 0 (the end of the warm-up)
  bool ego_present = false;            // false once the ego has left the road
  VehicleState ego;
  std::vector<VehicleState> vehicles;  // every other vehicle on the road (SUMO's order)
  std::vector<Collision> collisions;   // of the last step
  /// The ego, on the acceleration lane, was stopped by its end this step: the lane end is a wall
  /// to SUMO (it stops the vehicle there and reports no collision).
  bool ego_stopped_at_lane_end = false;
};

/// The caller's commands to the ego for the next step (EgoDriver::kExternal).
struct EgoCommand {
  double speed_mps = 0;          // [m/s] its speed at the end of the step: v + a dt for a
                                 // constant acceleration a over the step (ballistic update)
  bool change_to_target_lane = false;  // change from the acceleration lane at this step
};

class World {
 public:
  /// Starts the worker and waits for its greeting. Throws WorldError.
  explicit World(WorldOptions options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Starts the episode: SUMO with its files and seed, the warm-up, then the listed vehicles (flow
  /// vehicles in their way removed) and the ego placed. The state at t = 0. Throws WorldError.
  WorldState load(const Episode& e);

  /// One SUMO step: the ego's command (ignored when SUMO drives it), cooperative yielding when the
  /// episode asks for it. Throws WorldError.
  WorldState step(const EgoCommand& c = {});

  pid_t worker_pid() const;                    // -1 when no worker runs
  std::filesystem::path log_file() const;      // SUMO's output of the current worker

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The road-level state of a raw snapshot (exposed for tests): vehicles mapped onto the road,
/// the ego separated, time taken from t0_s.
WorldState map_snapshot(const Network& n, const protocol::Snapshot& s, const std::string& ego_id,
                        double t0_s);

}  // namespace merge::sumo
