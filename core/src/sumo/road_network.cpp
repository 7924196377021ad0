#include "merge/sumo/road_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace merge::sumo {

namespace {

/// Splits closer than this to a boundary are dropped (no sliver edges) [m].
constexpr double kMinEdgeLengthM = 1.0;
/// How far to the side of the main road the ramp begins (drawing only; lengths are explicit) [m].
constexpr double kRampOffsetM = 30.0;

std::string xml_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", x);
  return buf;
}

/// [from, to] cut at the speed-limit points strictly inside it.
std::vector<double> cuts(double from_m, double to_m, const dmdp::SpeedLimit& limit) {
  std::vector<double> out{from_m};
  for (const auto& p : limit.points)
    if (p.l_m > out.back() + kMinEdgeLengthM && p.l_m < to_m - kMinEdgeLengthM) out.push_back(p.l_m);
  out.push_back(to_m);
  return out;
}

/// The limit over [a, b] of a piecewise-linear profile with no point strictly inside: the smaller
/// end (the conservative constant for the whole edge).
double span_limit(const dmdp::SpeedLimit& limit, double a_m, double b_m) {
  return std::max(kMinEdgeSpeedMps, std::min(limit.at(a_m), limit.at(b_m)));
}

void check(const RoadGeometry& g) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("road network: " + what); };
  if (g.main_lanes < 1) bad("main_lanes must be >= 1");
  if (!(g.lane_end_m > g.merge_start_m)) bad("lane_end_m must be > merge_start_m");
  if (!(g.ramp_start_m < g.merge_start_m - kMinEdgeLengthM)) bad("ramp_start_m must be before merge_start_m");
  if (!(g.main_start_m < g.merge_start_m - kMinEdgeLengthM)) bad("main_start_m must be before merge_start_m");
  if (!(g.main_end_m > g.lane_end_m + kMinEdgeLengthM)) bad("main_end_m must be after lane_end_m");
  if (!(g.target_speed_mps > 0)) bad("target_speed_mps must be > 0");
  if (g.ramp_limit.points.empty()) bad("the ramp's speed limit needs a point");
  for (const double x : {g.merge_start_m, g.lane_end_m, g.ramp_start_m, g.main_start_m, g.main_end_m})
    if (!std::isfinite(x)) bad("positions must be finite");
}

EdgeSpan main_edge(const std::string& id, double a, double b, const RoadGeometry& g) {
  return {id, a, b, g.main_lanes, 1,
          std::vector<double>(static_cast<std::size_t>(g.main_lanes), g.target_speed_mps)};
}

}  // namespace

const EdgeSpan* Network::find(const std::string& edge_id) const {
  for (const auto& e : edges)
    if (e.id == edge_id) return &e;
  return nullptr;
}

std::vector<std::string> Network::route_from(int road_lane, double l_m) const {
  const auto& route = road_lane == 0 ? ramp_route : main_route;
  std::vector<std::string> out;
  for (const auto& id : route) {
    const EdgeSpan* e = find(id);
    // The edge holding l_m (its end belongs to the next edge, except at the road's end).
    if (!out.empty() || l_m < e->end_m || id == route.back()) out.push_back(id);
  }
  return out;
}

Network make_network(const RoadGeometry& g) {
  check(g);
  Network n;
  n.geometry = g;
  const std::vector<double> ramp = cuts(g.ramp_start_m, g.merge_start_m, g.ramp_limit);
  for (std::size_t k = 0; k + 1 < ramp.size(); ++k) {
    const std::string id = "ramp" + std::to_string(k);
    n.edges.push_back({id, ramp[k], ramp[k + 1], 1, 0, {span_limit(g.ramp_limit, ramp[k], ramp[k + 1])}});
    n.ramp_route.push_back(id);
  }
  n.edges.push_back(main_edge("main_in", g.main_start_m, g.merge_start_m, g));
  n.main_route.push_back("main_in");
  const std::vector<double> sect = cuts(g.merge_start_m, g.lane_end_m, g.ramp_limit);
  for (std::size_t k = 0; k + 1 < sect.size(); ++k) {
    EdgeSpan e = main_edge("merge" + std::to_string(k), sect[k], sect[k + 1], g);
    e.lanes += 1;
    e.lane_offset = 0;
    e.lane_speed_mps.insert(e.lane_speed_mps.begin(), span_limit(g.ramp_limit, sect[k], sect[k + 1]));
    n.edges.push_back(e);
    n.ramp_route.push_back(e.id);
    n.main_route.push_back(e.id);
  }
  n.edges.push_back(main_edge("main_out", g.lane_end_m, g.main_end_m, g));
  n.ramp_route.push_back("main_out");
  n.main_route.push_back("main_out");
  return n;
}

namespace {

const char* kXmlHead = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

/// Node ids: "n_<edge id>_from" would repeat; nodes are named by their position on the road.
std::string node_at(const std::string& road, double l_m) { return road + "_" + xml_number(l_m); }

std::string node_line(const std::string& id, double x, double y) {
  return "  <node id=\"" + id + "\" x=\"" + xml_number(x) + "\" y=\"" + xml_number(y) +
         "\" type=\"priority\"/>\n";
}

std::string edge_line(const EdgeSpan& e, const std::string& from, const std::string& to,
                      int priority) {
  // The edge's speed is its leftmost lane's (a main lane's); only a lane that differs (the
  // acceleration lane) gets its own. (Lane speeds on every lane would hide the acceleration lane
  // from netconvert, which then does not mark it acceleration="1".)
  const double edge_speed = e.lane_speed_mps.back();
  std::string s = "  <edge id=\"" + e.id + "\" from=\"" + from + "\" to=\"" + to +
                  "\" numLanes=\"" + std::to_string(e.lanes) + "\" priority=\"" +
                  std::to_string(priority) + "\" length=\"" + xml_number(e.length_m()) +
                  "\" speed=\"" + xml_number(edge_speed) + "\">\n";
  for (std::size_t k = 0; k < e.lane_speed_mps.size(); ++k)
    if (e.lane_speed_mps[k] != edge_speed)
      s += "    <lane index=\"" + std::to_string(k) + "\" speed=\"" + xml_number(e.lane_speed_mps[k]) + "\"/>\n";
  return s + "  </edge>\n";
}

/// Connections lane by lane between consecutive edges of the routes: each project lane continues
/// where both edges have it (so lane 0 of the last merge edge, the acceleration lane, has none).
std::string connections(const Network& n) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto* route : {&n.ramp_route, &n.main_route})
    for (std::size_t k = 0; k + 1 < route->size(); ++k) {
      std::pair<std::string, std::string> p{(*route)[k], (*route)[k + 1]};
      if (std::find(pairs.begin(), pairs.end(), p) == pairs.end()) pairs.push_back(p);
    }
  std::string s;
  for (const auto& [from, to] : pairs) {
    const EdgeSpan& a = *n.find(from);
    const EdgeSpan& b = *n.find(to);
    for (int lane = a.lane_offset; lane < a.lane_offset + a.lanes; ++lane)
      if (b.has_lane(lane))
        s += "  <connection from=\"" + a.id + "\" to=\"" + b.id + "\" fromLane=\"" +
             std::to_string(lane - a.lane_offset) + "\" toLane=\"" +
             std::to_string(lane - b.lane_offset) + "\"/>\n";
  }
  return s;
}

}  // namespace

PlainXml plain_xml(const Network& n) {
  const RoadGeometry& g = n.geometry;
  PlainXml x;
  x.nodes = std::string(kXmlHead) + "<nodes>\n";
  x.edges = std::string(kXmlHead) + "<edges>\n";
  // Main road on y = 0; the ramp comes in from the side, reaching the road at merge_start_m.
  for (const auto& id : n.main_route) {
    const EdgeSpan& e = *n.find(id);
    if (id == n.main_route.front()) x.nodes += node_line(node_at("main", e.start_m), e.start_m, 0.0);
    x.nodes += node_line(node_at("main", e.end_m), e.end_m, 0.0);
    x.edges += edge_line(e, node_at("main", e.start_m), node_at("main", e.end_m), 3);
  }
  const double ramp_len = g.merge_start_m - g.ramp_start_m;
  for (const auto& id : n.ramp_route) {
    const EdgeSpan& e = *n.find(id);
    if (e.start_m >= g.merge_start_m) break;
    const double y0 = -kRampOffsetM * (g.merge_start_m - e.start_m) / ramp_len;
    if (id == n.ramp_route.front()) x.nodes += node_line(node_at("ramp", e.start_m), e.start_m, y0);
    const bool joins = e.end_m >= g.merge_start_m;
    const std::string to = joins ? node_at("main", e.end_m) : node_at("ramp", e.end_m);
    if (!joins) x.nodes += node_line(to, e.end_m, -kRampOffsetM * (g.merge_start_m - e.end_m) / ramp_len);
    x.edges += edge_line(e, node_at("ramp", e.start_m), to, 1);
  }
  x.nodes += "</nodes>\n";
  x.edges += "</edges>\n";
  x.connections = std::string(kXmlHead) + "<connections>\n" + connections(n) + "</connections>\n";
  return x;
}

}  // namespace merge::sumo
