// The end-of-horizon condition of the safe model (problem_builder.hpp, docs/simulation.md).
//
// For one row of settled speeds [u_lo, u_hi) and one vehicle whose predicted prohibited zone at
// the end of the horizon is [r, f] and moves on at speed v, holding u from position l keeps the
// ego behind the zone over the active interval [tau_a, T] (where the zones act) when it is behind
// at both ends (the relative motion is linear), and ahead likewise. Being behind is hardest for
// the fastest speed of the row and being ahead for the slowest, so a row is allowed where every
// speed of it is: behind at u_hi, or ahead at u_lo, or never reaching the zones within T at u_hi.
// Each condition is a bound on l, so each vehicle forbids one interval of l per row and region.
#include <algorithm>
#include <cmath>
#include <limits>

#include "merge/scenario/zones.hpp"
#include "merge/sim/problem_builder.hpp"
#include "merge/sim/rss.hpp"

namespace merge::sim {
namespace {

constexpr double kSpeedStep = 0.1;  // [m/s] rows of the terminal set
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Zone {
  double r, f, v;   // [m] rear and front bound at the end of the horizon, [m/s] speed after it
  double lo, hi;    // [m] the vehicle's front position interval at the end of the horizon
  double length_m;
};

struct Row {
  double u_lo, u_hi;
};

void add(std::vector<dmdp::PositionInterval>& out, double lo, double hi) {
  if (lo <= hi) out.push_back({lo, hi});
}

// The interval where the zone is neither safely behind nor ahead, with the zones acting from
// z_from on (-inf once merged), for a hold of T seconds.
void forbid_hold(std::vector<dmdp::PositionInterval>& out, const Zone& z, const Row& row,
                 double z_from, double T, double stop_ok_up_to) {
  // Region l >= z_from: the active interval starts now.
  const double b_post = std::min(z.r, z.r + (z.v - row.u_hi) * T);
  const double a_post = std::max(z.f, z.f + (z.v - row.u_lo) * T);
  add(out, std::max(b_post, z_from), a_post);
  if (!std::isfinite(z_from)) return;
  // Region l < z_from: the ego enters the zones' stretch at tau_a = (z_from - l) / u.
  double b_entry, a_entry;
  if (z.v > 0) {
    b_entry = z_from - row.u_hi * (z_from - z.r) / z.v;
    a_entry = row.u_lo > 0 ? z_from - row.u_lo * (z_from - z.f) / z.v : kInf;
  } else {
    b_entry = z.r > z_from ? kInf : -kInf;
    a_entry = (z.f < z_from && row.u_lo > 0) ? -kInf : kInf;
  }
  const double b_pre = std::min(b_entry, z.r + (z.v - row.u_hi) * T);
  const double a_pre = std::max(a_entry, z.f + (z.v - row.u_lo) * T);
  const double never = z_from - row.u_hi * T;  // does not reach z_from within T
  add(out, std::max({b_pre, never, stop_ok_up_to}), std::min(a_pre, std::nextafter(z_from, -kInf)));
}

// Positions from which holding the row's speeds surely merges: merge_by reached within T, and
// the RSS gap to every vehicle there; the complement, as intervals.
void forbid_uncertain_merge(std::vector<dmdp::PositionInterval>& out, const scenario::Scenario& s,
                            const std::vector<Zone>& zones, const Row& row, double T,
                            double from) {
  const double mb = s.road.merge_by_m, Le = s.ego.length_m;
  add(out, from, std::nextafter(mb - row.u_lo * T, -kInf));
  for (const Zone& z : zones) {
    const double dl = rss_safe_distance_m(s.merge_rule.rss, row.u_hi, z.v);  // ego behind it
    const double df = rss_safe_distance_m(s.merge_rule.rss, z.v, row.u_lo);  // ego ahead of it
    // At or past merge_by (now): ok behind the vehicle by dl or ahead of it by df.
    add(out, std::max({from, mb, z.lo - z.length_m - dl}), z.hi + Le + df);
    // Before merge_by: at merge_by after (mb - l)/u, the vehicle moved on by v (mb - l)/u.
    const double k_lead = dl + z.length_m + mb - z.lo, k_follow = mb - Le - z.hi - df;
    double lo, hi;
    if (z.v > 0) {
      lo = mb - row.u_hi * k_lead / z.v;
      hi = row.u_lo > 0 ? mb - row.u_lo * k_follow / z.v : kInf;
    } else {
      lo = k_lead <= 0 ? kInf : -kInf;
      hi = k_follow >= 0 ? -kInf : kInf;
    }
    add(out, std::max(from, lo), std::min(hi, std::nextafter(mb, -kInf)));
  }
}

std::vector<dmdp::PositionInterval> merged_intervals(std::vector<dmdp::PositionInterval> v) {
  std::sort(v.begin(), v.end(),
            [](const dmdp::PositionInterval& a, const dmdp::PositionInterval& b) { return a.lo_m < b.lo_m; });
  std::vector<dmdp::PositionInterval> out;
  for (const auto& x : v) {
    if (!out.empty() && x.lo_m <= out.back().hi_m) out.back().hi_m = std::max(out.back().hi_m, x.hi_m);
    else out.push_back(x);
  }
  return out;
}

}  // namespace

dmdp::TerminalSet terminal_set(const scenario::Scenario& s, double ego_l_m,
                               const std::vector<PredictedVehicle>& vehicles, bool merged,
                               double T) {
  const auto& lat = s.planner.lattice;
  const double Th = lat.dt_s * lat.horizon_steps;
  const double cell = std::max(lat.thinning.cell_m, 0.0);
  // Margins: the settling of the acceleration, a thinned cell, the zones' inter-lattice widening.
  const double margin = settle_margin_m(lat) + cell + 0.05;
  std::vector<Zone> zones;
  for (const PredictedVehicle& p : vehicles) {
    const double lo = p.lo_m(Th), hi = p.hi_m(Th);
    zones.push_back({lo + p.offsets.pr_m - margin, hi + p.offsets.pf_m + margin, p.v_mps, lo, hi,
                     p.length_m});
  }
  const double z_from = merged ? -kInf : s.road.merge_start_m;
  // Only the end positions the ego can reach matter.
  const double L0 = ego_l_m - 1.0, L1 = ego_l_m + lat.v_cap_mps * Th + 5.0;
  dmdp::TerminalSet ts;
  ts.speed_step_mps = kSpeedStep;
  const double u_top = lat.v_cap_mps + lat.a_max_mps2 * lat.a_max_mps2 / (2.0 * lat.j_max_mps3);
  const auto rows = static_cast<std::size_t>(std::ceil(u_top / kSpeedStep)) + 1;
  ts.forbidden.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    const Row row{kSpeedStep * static_cast<double>(i),
                  i + 1 == rows ? kInf : kSpeedStep * static_cast<double>(i + 1)};
    const double u_hi = std::min(row.u_hi, u_top + 5.0);
    std::vector<dmdp::PositionInterval> f;
    const double stop_ok_up_to =
        merged ? -kInf : s.road.merge_start_m - 0.5 - cell - stop_distance_bound_m(lat, u_hi);
    for (const Zone& z : zones) forbid_hold(f, z, {row.u_lo, u_hi}, z_from, T, stop_ok_up_to);
    if (!merged && T > 0) {
      const double stop_by_lane_end = s.road.lane_end_m - 0.5 - cell - stop_distance_bound_m(lat, u_hi);
      std::vector<dmdp::PositionInterval> uncertain;
      forbid_uncertain_merge(uncertain, s, zones, {row.u_lo, u_hi}, T, std::nextafter(stop_by_lane_end, kInf));
      f.insert(f.end(), uncertain.begin(), uncertain.end());
    }
    for (auto& x : f) {
      x.lo_m = std::max(x.lo_m, L0 - 1.0);
      x.hi_m = std::min(x.hi_m, L1 + 1.0);
    }
    f.erase(std::remove_if(f.begin(), f.end(), [](const auto& x) { return !(x.lo_m <= x.hi_m); }), f.end());
    ts.forbidden[i] = merged_intervals(std::move(f));
  }
  return ts;
}

}  // namespace merge::sim
