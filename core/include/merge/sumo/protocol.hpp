#pragma once
// The messages between merge::sumo::World and the SUMO worker process (merge-studio-sumo-worker),
// over a Unix socket pair (the worker's fd 3). A frame is a 4-byte length (native byte order: both
// ends are on one machine), a type byte and the payload; numbers are raw doubles / int32, strings
// a uint32 length and their bytes. Every request is answered by a Snapshot or an Error, except
// Close (no answer). The worker first sends Hello.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace merge::sumo::protocol {

inline constexpr std::uint32_t kMagic = 0x4d535357;  // "MSSW"
inline constexpr std::int32_t kVersion = 1;
inline constexpr std::uint32_t kMaxFrameBytes = 64u << 20;

enum class Type : std::uint8_t {
  kHello = 1,     // worker -> parent: magic, version
  kStart = 2,     // parent -> worker: StartRequest (starts or reloads the simulation)
  kAdvance = 3,   // parent -> worker: steps (int32), nothing controlled
  kInsert = 4,    // parent -> worker: InsertRequest
  kStep = 5,      // parent -> worker: StepRequest
  kClose = 6,     // parent -> worker: end the process
  kSnapshot = 7,  // worker -> parent
  kError = 8,     // worker -> parent: a message; the worker stays usable
};

/// A malformed message (truncated, unknown type, oversized frame).
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StartRequest {
  std::vector<std::string> sumo_args;  // SUMO's command line without the program name
};

/// One vehicle to add at the current time, in SUMO's terms.
struct Placement {
  std::string id, type_id;
  std::vector<std::string> edges;  // its route, from the edge it starts on
  std::int32_t lane = 0;           // SUMO lane index on edges.front()
  double pos_m = 0, speed_mps = 0; // front bumper position on that lane, speed
  double max_speed_mps = 0;        // > 0: its desired speed (setMaxSpeed); 0: the type's
  double length_m = 0;             // > 0: its length (setLength); 0: the type's
  bool external = false;           // speed mode 0 and lane-change mode 0 (the caller drives it)
};

/// Removes `remove` (vehicles in the way), adds `add`, runs one step (SUMO inserts vehicles at
/// the end of a step, so they stand where they were placed) and applies their control modes.
/// An Error if any of them was not inserted.
struct InsertRequest {
  std::vector<std::string> remove;
  std::vector<Placement> add;
};

/// One step with the externally driven vehicle's commands.
struct StepRequest {
  std::string ego_id;                 // "" or absent: no command
  bool set_speed = false;
  double speed_mps = 0;               // setSpeed: its speed at the end of the step
  std::int32_t change_lane = -1;      // >= 0: changeLane(ego, lane, lane_change_duration_s)
  double lane_change_duration_s = 0;
  std::string yield_id;               // "" none; else openGap(yield_id, ..., reference = ego)
  double yield_time_gap_s = 0, yield_space_gap_m = 0, yield_duration_s = 0, yield_max_decel_mps2 = 0;
};

struct RawVehicle {
  std::string id, edge;
  std::int32_t lane = 0;
  double pos_m = 0, speed_mps = 0, accel_mps2 = 0, length_m = 0;
};

struct RawCollision {
  std::string collider, victim, type, lane_id;
  double pos_m = 0;
};

struct Snapshot {
  double t_s = 0;
  std::vector<RawVehicle> vehicles;       // every vehicle in the network
  std::vector<RawCollision> collisions;   // those of the last step
};

std::string encode(const StartRequest& m);
std::string encode(const InsertRequest& m);
std::string encode(const StepRequest& m);
std::string encode(const Snapshot& m);
std::string encode_hello();
std::string encode_steps(std::int32_t steps);
std::string encode_text(const std::string& text);

StartRequest decode_start(const std::string& payload);
InsertRequest decode_insert(const std::string& payload);
StepRequest decode_step(const std::string& payload);
Snapshot decode_snapshot(const std::string& payload);
std::int32_t decode_version_of_hello(const std::string& payload);  // throws on a bad magic
std::int32_t decode_steps(const std::string& payload);
std::string decode_text(const std::string& payload);

struct Frame {
  Type type = Type::kError;
  std::string payload;
};

/// Writes a whole frame (retrying short writes; no SIGPIPE). False when the peer is gone.
bool write_frame(int fd, Type type, const std::string& payload);

enum class ReadStatus { kOk, kClosed, kTimeout };
/// Reads one frame; timeout_ms < 0 waits for ever. Throws ProtocolError on an oversized frame.
ReadStatus read_frame(int fd, int timeout_ms, Frame& out);

}  // namespace merge::sumo::protocol
