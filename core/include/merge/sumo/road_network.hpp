#pragma once
// The scenario's road as a SUMO network (docs/sumo.md): which edges, where they start and end on
// the project's longitudinal axis l, how many lanes each has and their limits, and the plain XML
// (nodes, edges, connections) that netconvert turns into a .net.xml.
//
// Layout, upstream to downstream (l increases in the driving direction, every edge straight along
// l, lengths set explicitly, no internal junction lanes, so l = edge start + lane position):
//   main_in   [main_start, merge_start)   main_lanes lanes
//   ramp<k>   [ramp_start, merge_start)   1 lane, split at the ramp's speed-limit points
//   merge<k>  [merge_start, lane_end)     main_lanes + 1 lanes: lane 0 is the acceleration lane,
//                                         split at the speed-limit points inside the section; the
//                                         last one's lane 0 has no successor (a lane drop)
//   main_out  [lane_end, main_end)        main_lanes lanes
// Project lanes: 0 = the ego's lane (ramp, then acceleration lane), 1 = the target lane (the
// rightmost main lane), 2.. further left. SUMO lane k of an edge is project lane k + lane_offset.
#include <string>
#include <vector>

#include "merge/dmdp/problem.hpp"

namespace merge::sumo {

/// What the network is generated from.
struct RoadGeometry {
  double merge_start_m = 200.0;      // [m] the acceleration lane starts (scenario road)
  double lane_end_m = 550.0;         // [m] it ends: > merge_start_m
  double target_speed_mps = 27.78;   // [m/s] limit of every main lane, > 0
  dmdp::SpeedLimit ramp_limit = dmdp::SpeedLimit::constant(27.78);  // v_max(l) of lane 0
  int main_lanes = 2;                // >= 1
  double ramp_start_m = 0.0;         // [m] the ramp begins, < merge_start_m
  double main_start_m = -500.0;      // [m] the main road begins, < merge_start_m
  double main_end_m = 1050.0;        // [m] the main road ends, > lane_end_m
};

/// One edge of the network.
struct EdgeSpan {
  std::string id;
  double start_m = 0, end_m = 0;     // [m] on l; length = end - start
  int lanes = 1;
  int lane_offset = 0;               // project lane = SUMO lane + lane_offset
  std::vector<double> lane_speed_mps;  // [m/s] SUMO's limit of each lane (index = SUMO lane)
  double length_m() const { return end_m - start_m; }
  /// The project lanes the edge carries: [lane_offset, lane_offset + lanes).
  bool has_lane(int road_lane) const { return road_lane >= lane_offset && road_lane < lane_offset + lanes; }
};

struct Network {
  RoadGeometry geometry;
  std::vector<EdgeSpan> edges;             // ramp edges, main_in, merge edges, main_out
  std::vector<std::string> main_route;     // main_in, merge..., main_out
  std::vector<std::string> ramp_route;     // ramp..., merge..., main_out

  const EdgeSpan* find(const std::string& edge_id) const;
  /// The edges a vehicle on `road_lane` whose front is at l_m drives from there on (its route).
  std::vector<std::string> route_from(int road_lane, double l_m) const;
};

/// Speeds below this are raised to it in the network (SUMO wants a positive limit) [m/s].
inline constexpr double kMinEdgeSpeedMps = 0.1;

/// Lays out the edges. Throws std::invalid_argument naming the field when the geometry is not
/// a valid road (ordering of the positions, lanes, speeds).
Network make_network(const RoadGeometry& g);

/// netconvert's inputs: plain XML files (nodes, edges, connections).
struct PlainXml {
  std::string nodes, edges, connections;
};
PlainXml plain_xml(const Network& n);

}  // namespace merge::sumo
