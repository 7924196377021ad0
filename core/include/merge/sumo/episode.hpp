#pragma once
// Everything a SUMO world needs to run one scenario (docs/sumo.md): the network and route files
// (generated, cached by content), SUMO's options, and who is placed where at t = 0.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "merge/scenario/scenario.hpp"
#include "merge/scenario/traffic.hpp"
#include "merge/sumo/net_cache.hpp"
#include "merge/sumo/road_network.hpp"

namespace merge::sumo {

/// Who drives the ego: the caller (a planner: speed and lane change every step) or SUMO's own
/// Krauss car-following and LC2013 lane changing (a baseline).
enum class EgoDriver { kExternal, kSumo };

/// A vehicle placed at t = 0.
struct Placement {
  std::string id;
  int lane = 1;            // road lane (0 = ramp / acceleration lane, 1 = target lane)
  double l_m = 0;          // [m] front bumper
  double v_mps = 0;        // [m/s]; the listed vehicles keep it as their desired speed
  double length_m = 5.0;   // [m]
};

struct Episode {
  Network network;
  std::filesystem::path net_file, route_file;
  double step_s = 0.1;           // [s] SUMO's step length
  int warmup_steps = 600;        // steps of traffic before t = 0
  std::int64_t seed = 1;
  std::vector<Placement> vehicles;  // the scenario's listed vehicles
  Placement ego;                    // on lane 0 (the ramp, or the acceleration lane)
  EgoDriver driver = EgoDriver::kExternal;
  scenario::Cooperation cooperation;
  // Flow vehicles closer to a placed vehicle than its safe gap are removed when it is placed:
  // the rear one of the two at speed v_r, the front one at v_f, the bumper gap must be at least
  // clear_gap_m + clear_gap_s v_r + max(0, v_r^2 - v_f^2) / (2 clear_decel_mps2).
  double clear_gap_s = 1.0;         // [s]
  double clear_gap_m = 2.5;         // [m]
  double clear_decel_mps2 = 4.5;    // [m/s^2]
};

/// How far the generated road reaches beyond the scenario's positions [m].
inline constexpr double kUpstreamRoadM = 600.0;
inline constexpr double kDownstreamRoadM = 600.0;
inline constexpr double kRampBeforeEgoM = 50.0;

/// The road of a scenario: its merge section and limits, main_lanes from the traffic block, and
/// room upstream of every vehicle for the flows and downstream of the lane end.
RoadGeometry road_geometry(const scenario::Scenario& s, const scenario::TrafficSpec& t);

struct EpisodeFiles {
  std::filesystem::path cache_dir = default_cache_dir();
  NetconvertOptions netconvert;
};

/// Builds (or finds in the cache) the network and route files and places the vehicles. Throws
/// std::runtime_error when netconvert fails, std::invalid_argument for what SUMO cannot model
/// (the ego at or beyond the lane end, a listed vehicle named "ego" or like a flow vehicle,
/// "flow<lane>.<n>").
Episode make_episode(const scenario::Scenario& s, const scenario::TrafficSpec& t, EgoDriver driver,
                     const EpisodeFiles& files = {});

/// SUMO's command line (without the program name) for the episode.
std::vector<std::string> sumo_arguments(const Episode& e);

}  // namespace merge::sumo
