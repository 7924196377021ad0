#include "merge/study/scenario_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/zones.hpp"
#include "merge/sim/behaviour.hpp"
#include "merge/sim/rss.hpp"

namespace merge::study {

const char* to_string(TrafficKind k) {
  switch (k) {
    case TrafficKind::kConstant: return "constant";
    case TrafficKind::kWithinBounds: return "within_bounds";
    case TrafficKind::kBeyondBounds: return "beyond_bounds";
  }
  return "?";
}

dmdp::LatticeParams reference_grid(const std::string& name, int threads) {
  dmdp::LatticeParams p = scenario::PlannerSettings::default_lattice();
  p.threads = threads;
  if (name == "R1") return p;
  if (name == "R0") {
    p.dj_mps3 = 1.0;
    p.thinning = {1, 0.0};
    return p;
  }
  if (name == "coarse") {
    p.dt_s = 1.0;
    p.dj_mps3 = 1.0;
    p.horizon_steps = 8;
    p.thinning = {1, 1.0};
    return p;
  }
  throw std::invalid_argument("unknown grid '" + name + "' (R1, R0 or coarse)");
}

namespace {

// splitmix64: a small generator whose stream is the same with every compiler and library.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uni(double a, double b) {
    return a + (b - a) * (static_cast<double>(next() >> 11) * 0x1.0p-53);
  }
  int integer(int lo, int hi) {  // in [lo, hi]
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool chance(double p) { return uni(0.0, 1.0) < p; }
};

constexpr double kWitnessJerk = 1.0;   // [m/s^3]
constexpr double kSampleDt = 0.05;     // [s] of the witness and consistency checks
constexpr double kZoneMargin = 3.0;    // [m] the witness keeps from every prohibited zone
constexpr double kRssMargin = 1.0;     // [m] and beyond the RSS distance
constexpr double kVehicleGap = 2.0;    // [m] no vehicle comes closer to the one ahead of it

// [m] the witness's stop from v at accel_mps2 (jerk 1 m/s^3), bounded above.
double witness_stop_distance_m(double v, double accel_mps2) {
  return v * v / (2.0 * accel_mps2) + v * accel_mps2 / (2.0 * kWitnessJerk) + 5.0;
}

scenario::Road draw_road(Rng& r, const scenario::Ego& ego, bool stoppable) {
  scenario::Road road;
  road.merge_start_m = ego.l_m + r.uni(100.0, 300.0);
  if (stoppable)
    road.merge_start_m = std::max(road.merge_start_m, ego.l_m + witness_stop_distance_m(ego.v_mps, 1.5));
  road.lane_end_m = road.merge_start_m + r.uni(150.0, 400.0);
  road.merge_by_m = road.merge_start_m + r.uni(0.0, 0.5) * (road.lane_end_m - road.merge_start_m);
  road.target_lane_speed_limit_mps = r.uni(20.0, 35.0);
  return road;
}

// 1-3 points: the ego's speed up to the first (40-150 m ahead), then changes no steeper than
// v |dv/dl| <= 1 m/s^2, so that a jerk-limited ego can follow them.
dmdp::SpeedLimit draw_speed_limit(Rng& r, const scenario::Ego& ego) {
  dmdp::SpeedLimit lim;
  const int n = r.integer(1, 3);
  double x = ego.l_m + r.uni(40.0, 150.0), v = ego.v_mps;
  lim.points.push_back({x, v});
  for (int i = 1; i < n; ++i) {
    const double w = std::clamp(v + r.uni(-10.0, 8.0), 8.0, 33.0);
    const double need = std::abs(w - v) * std::max(w, v) / 1.0;
    x += std::max(r.uni(40.0, 250.0), need);
    lim.points.push_back({x, w});
    v = w;
  }
  return lim;
}

scenario::ZoneSpec draw_zones(Rng& r, double vehicle_length_m, double ego_length_m) {
  scenario::ZoneSpec z;
  if (r.chance(0.5)) {
    z.kind = scenario::ZoneKind::kOffsets;
    z.offsets.pr_m = -(vehicle_length_m + r.uni(3.0, 15.0));
    z.offsets.cr_m = z.offsets.pr_m - r.uni(5.0, 30.0);
    z.offsets.pf_m = ego_length_m + r.uni(3.0, 15.0);
    z.offsets.cf_m = z.offsets.pf_m + r.uni(5.0, 30.0);
  } else {
    z.kind = scenario::ZoneKind::kHeadway;
    z.prohibited = {r.uni(2.0, 5.0), r.uni(0.1, 0.6)};
    z.caution = {z.prohibited.standstill_m + r.uni(2.0, 12.0),
                 z.prohibited.time_gap_s + r.uni(0.2, 1.0)};
  }
  return z;
}

scenario::Behaviour draw_behaviour(Rng& r, const GeneratorOptions& o) {
  scenario::Behaviour b;
  if (o.traffic == TrafficKind::kConstant) return b;
  b.kind = scenario::BehaviourKind::kScripted;
  const int n = r.integer(1, 3);
  std::vector<double> times;
  for (int i = 0; i < n; ++i) times.push_back(r.uni(0.0, o.duration_s - 5.0));
  std::sort(times.begin(), times.end());
  const double bound = std::min(o.traffic_accel_mps2, o.traffic_decel_mps2);
  for (int i = 0; i < n; ++i) {
    if (i > 0 && times[static_cast<std::size_t>(i)] <= b.changes.back().t_s) continue;
    const double a = o.traffic == TrafficKind::kWithinBounds ? r.uni(0.3, bound) : r.uni(2.5, 5.0);
    b.changes.push_back({times[static_cast<std::size_t>(i)], r.uni(10.0, 32.0), a});
  }
  return b;
}

// The ego's speed limit where the witness is: the ramp profile, and no more than the target
// lane's limit from the merge start on (the witness may merge anywhere in the section).
bool witness_within_limits(const scenario::Scenario& s, const std::vector<WitnessSample>& m) {
  for (const WitnessSample& w : m) {
    double lim = s.speed_limit.at(w.l_m);
    if (w.l_m >= s.road.merge_start_m) lim = std::min(lim, s.road.target_lane_speed_limit_mps);
    if (w.v_mps > lim + 1e-9 || w.v_mps > s.planner.lattice.v_cap_mps) return false;
  }
  return true;
}

// A witness that respects the limits: a stop before the section when the ego can make one and
// the draw says so (or nothing else fits), else a merge that reaches merge_by 5 s before the end.
Witness draw_witness(Rng& r, const scenario::Scenario& s, const GeneratorOptions& o) {
  const bool prefer_stop = r.chance(0.15);
  for (int attempt = 0; attempt < 40; ++attempt) {
    Witness w;
    w.stops = prefer_stop || attempt >= 30;
    w.target_speed_mps = w.stops ? 0.0 : r.uni(8.0, s.planner.lattice.v_cap_mps);
    w.accel_mps2 = r.uni(0.5, 1.5);
    w.start_s = r.uni(0.0, 2.0);
    const auto m = witness_motion(s.ego, w, o.duration_s, kSampleDt);
    if (!witness_within_limits(s, m)) continue;
    if (w.stops) {
      if (m.back().l_m < s.road.merge_start_m - 1.0) return w;
      continue;
    }
    for (const WitnessSample& x : m)
      if (x.l_m >= s.road.merge_by_m) {
        if (x.t_s <= o.duration_s - 5.0) return w;
        break;
      }
  }
  // The firmest stop the witness has: always within the limits (it only slows down).
  return {true, 0.0, 1.5, 0.0};
}

struct Placed {
  sim::VehicleMotion motion;
  scenario::Vehicle vehicle;
};

// The witness stays outside the vehicle's prohibited zone (with a margin) and at the RSS distance
// from it whenever the witness is at or beyond the merge start.
bool fits_witness(const scenario::Scenario& s, const std::vector<WitnessSample>& m,
                  const Placed& p) {
  for (const WitnessSample& w : m) {
    if (w.l_m < s.road.merge_start_m) continue;
    const sim::MotionState st = p.motion.at(w.t_s);
    const dmdp::ZoneBounds z = scenario::zone_bounds(p.vehicle.zones, st.l_m, st.v_mps,
                                                     p.vehicle.length_m, s.ego.length_m);
    if (w.l_m >= z.pr_m - kZoneMargin && w.l_m <= z.pf_m + kZoneMargin) return false;
    if (st.l_m > w.l_m) {
      if (st.l_m - p.vehicle.length_m - w.l_m < sim::rss_safe_distance_m(s.merge_rule.rss, w.v_mps, st.v_mps) + kRssMargin)
        return false;
    } else if (w.l_m - s.ego.length_m - st.l_m <
               sim::rss_safe_distance_m(s.merge_rule.rss, st.v_mps, w.v_mps) + kRssMargin) {
      return false;
    }
  }
  return true;
}

// No vehicle ever comes within kVehicleGap of a vehicle that starts ahead of it.
bool consistent(const Placed& a, const std::vector<Placed>& others, double duration_s) {
  for (const Placed& b : others) {
    const bool a_ahead = a.vehicle.l_m > b.vehicle.l_m;
    const Placed& front = a_ahead ? a : b;
    const Placed& rear = a_ahead ? b : a;
    for (double t = 0.0; t <= duration_s + 1e-9; t += kSampleDt) {
      const double gap = front.motion.at(t).l_m - front.vehicle.length_m - rear.motion.at(t).l_m;
      if (gap < kVehicleGap) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<WitnessSample> witness_motion(const scenario::Ego& ego, const Witness& w,
                                          double duration_s, double dt_s) {
  std::vector<WitnessSample> out;
  double t = 0, l = ego.l_m, v = ego.v_mps, a = ego.a_mps2;
  out.push_back({t, l, v, a});
  const auto n = static_cast<long>(std::ceil(duration_s / dt_s - 1e-9));
  for (long i = 1; i <= n; ++i) {
    double a_target = 0.0;
    const double dv = w.target_speed_mps - v;
    if (t >= w.start_s - 1e-12 && std::abs(dv) > 1e-9) {
      a_target = dv > 0 ? w.accel_mps2 : -w.accel_mps2;
      // Bring the acceleration back to 0 when what is left of dv is what that takes.
      if (a * dv > 0 && std::abs(dv) <= a * a / (2.0 * kWitnessJerk) + 1e-9) a_target = 0.0;
    }
    const double j = std::clamp((a_target - a) / dt_s, -kWitnessJerk, kWitnessJerk);
    l += v * dt_s + 0.5 * a * dt_s * dt_s + j * dt_s * dt_s * dt_s / 6.0;
    v += a * dt_s + 0.5 * j * dt_s * dt_s;
    a += j * dt_s;
    if (v <= 0.0) v = 0.0, a = std::max(a, 0.0);
    if (std::abs(w.target_speed_mps - v) < 0.01 && std::abs(a) <= kWitnessJerk * dt_s) {
      v = w.target_speed_mps;
      a = 0.0;
    }
    t = static_cast<double>(i) * dt_s;
    out.push_back({t, l, v, a});
  }
  return out;
}

GeneratedScenario generate_scenario(std::uint64_t seed, const GeneratorOptions& o) {
  Rng r{seed * 0x2545F4914F6CDD1DULL + 0x1234567ULL};
  GeneratedScenario g;
  scenario::Scenario& s = g.scenario;
  s.name = "random-" + std::to_string(seed);
  s.description = std::string("generated (seed ") + std::to_string(seed) + ", " +
                  to_string(o.traffic) + " traffic)";
  s.ego = {0.0, r.uni(10.0, 28.0), 0.0, r.uni(4.2, 5.2)};
  const bool stoppable = o.stoppable_start || o.traffic != TrafficKind::kConstant;
  s.road = draw_road(r, s.ego, stoppable);
  s.speed_limit = draw_speed_limit(r, s.ego);
  s.planner.lattice = o.grid;
  s.sim = {o.duration_s, 10.0, 10.0};
  g.witness = draw_witness(r, s, o);
  const auto m = witness_motion(s.ego, g.witness, o.duration_s, kSampleDt);

  std::vector<Placed> placed;
  for (const int side : {+1, -1}) {
    const int n = r.integer(0, 8);
    double edge = s.ego.l_m;   // front of the nearest placed vehicle on this side (or the ego)
    double edge_length = 0.0;  // and its length
    for (int i = 0; i < n; ++i) {
      bool ok = false;
      for (int attempt = 0; attempt < 30 && !ok; ++attempt) {
        Placed p;
        scenario::Vehicle& v = p.vehicle;
        v.id = side > 0 ? "a" : "b";
        v.id += std::to_string(i + 1);
        v.length_m = r.chance(0.1) ? r.uni(10.0, 16.0) : r.uni(4.0, 5.5);
        v.l_m = side > 0 ? edge + (i == 0 ? r.uni(0.0, 100.0) : v.length_m + r.uni(3.0, 120.0))
                         : edge - (i == 0 ? r.uni(0.0, 100.0) : edge_length + r.uni(3.0, 120.0));
        v.v_mps = r.uni(15.0, 32.0);
        v.zones = draw_zones(r, v.length_m, s.ego.length_m);
        v.behaviour = draw_behaviour(r, o);
        p.motion = sim::VehicleMotion(v);
        ok = fits_witness(s, m, p) && consistent(p, placed, o.duration_s);
        if (ok) {
          edge = v.l_m;
          edge_length = v.length_m;
          placed.push_back(std::move(p));
        }
      }
      if (!ok) ++g.vehicles_left_out;
    }
  }
  std::sort(placed.begin(), placed.end(),
            [](const Placed& a, const Placed& b) { return a.vehicle.l_m > b.vehicle.l_m; });
  for (const Placed& p : placed) s.vehicles.push_back(p.vehicle);
  scenario::validate_scenario(s, s.name);
  return g;
}

}  // namespace merge::study
