#pragma once
// Synthetic figure data with known positions, for the render tests (no simulator needed).
#include <cmath>

#include "render/figure_data.hpp"

namespace merge::render::testing {

inline double dmdp_l(double t) { return 20.0 * t + 0.25 * t * t; }
inline double idm_l(double t) { return 20.0 * t - 0.05 * t * t; }
inline constexpr double kV1Start = 60.0, kV2Start = 5.0, kVehicleSpeed = 22.2;

inline FigureData synthetic_figure_data() {
  FigureData d;
  d.scenario = "synthetic";
  d.description = "Synthetic data with known positions for the render tests.";
  d.merge_start_m = 100;
  d.merge_by_m = 250;
  d.lane_end_m = 450;
  d.speed_limit = {{0, 22.2}, {150, 26.0}, {300, 20.0}};
  d.target_lane_speed_limit_mps = 22.2;
  d.a_max_mps2 = 2;
  d.j_max_mps3 = 2;
  EgoTrack a, b;
  a.planner = "DMDP";
  b.planner = "IDM";
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    a.t_s.push_back(t);
    a.l_m.push_back(dmdp_l(t));
    a.v_mps.push_back(20.0 + 0.5 * t);
    a.a_mps2.push_back(0.5 + 0.8 * std::sin(0.4 * t));
    a.j_mps3.push_back(0.32 * std::cos(0.4 * t) * 4);
    a.v_max_mps.push_back(22.2 + 0.02 * dmdp_l(t) * (dmdp_l(t) < 150 ? 1 : 0));
    b.t_s.push_back(t);
    b.l_m.push_back(idm_l(t));
    b.v_mps.push_back(20.0 - 0.1 * t);
    b.a_mps2.push_back(-0.1 - 0.6 * std::exp(-0.3 * t));
    b.j_mps3.push_back(k % 20 < 10 ? 0.5 : -0.5);
    if (k < 200) {
      a.plan_t_s.push_back(t);
      a.plan_ms.push_back(5.0 + 3.0 * std::sin(0.3 * t) + 0.05 * (k % 7));
      b.plan_t_s.push_back(t);
      b.plan_ms.push_back(0.002);
    }
  }
  a.merged = true;
  a.merge_t_s = 8.0;
  a.merge_l_m = dmdp_l(8.0);
  b.merged = true;
  b.merge_t_s = 12.0;
  b.merge_l_m = idm_l(12.0);
  d.egos = {a, b};
  for (int i = 0; i < 2; ++i) {
    VehicleTrack v;
    v.name = i == 0 ? "v1 (lead)" : "v2 (rear)";
    const double l0 = i == 0 ? kV1Start : kV2Start;
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.1 * k, l = l0 + kVehicleSpeed * t;
      v.t_s.push_back(t);
      v.l_m.push_back(l);
      v.v_mps.push_back(kVehicleSpeed);
      v.cr_m.push_back(l - 27);
      v.pr_m.push_back(l - 13);
      v.pf_m.push_back(l + 13);
      v.cf_m.push_back(l + 27);
    }
    d.vehicles.push_back(v);
  }
  // value map: 10 s horizon, reachable fan around 20 m/s, zero inside v1's zone
  ValueMap& m = d.value_map;
  d.has_value_map = true;
  m.dt_s = 0.5;
  m.cell_m = 0.5;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.5 * k;
    const double lo = 20 * t - 1.0 * t * t, hi = 20 * t + 1.0 * t * t;
    for (double l = std::floor(lo * 2) / 2; l <= hi; l += 0.5) {
      const double p = kV1Start + kVehicleSpeed * t;
      double v = 18.0 * std::exp(-std::pow((l - dmdp_l(t)) / (5 + 2 * t), 2)) + 2.0;
      if (l >= p - 13 && l <= p + 13) v = 0;
      m.cells.push_back({t, l, v});
    }
    dmdp::TrajectoryPoint tp;
    tp.t_s = t;
    tp.l_m = dmdp_l(t);
    tp.v_mps = 20 + 0.5 * t;
    m.plan.push_back(tp);
  }
  for (int i = 0; i < 2; ++i) {
    ValueMap::ZoneTrack z;
    z.name = d.vehicles[static_cast<std::size_t>(i)].name;
    const double l0 = i == 0 ? kV1Start : kV2Start;
    for (int k = 0; k <= 20; ++k) {
      const double t = 0.5 * k, l = l0 + kVehicleSpeed * t;
      z.t_s.push_back(t);
      z.cr_m.push_back(l - 27);
      z.pr_m.push_back(l - 13);
      z.pf_m.push_back(l + 13);
      z.cf_m.push_back(l + 27);
    }
    m.zones.push_back(z);
  }
  m.value = 20;
  d.metrics.columns = {"DMDP", "IDM"};
  d.metrics.rows = {{"merge time [s]", {"8.0", "12.0"}}, {"min gap [m]", {"14.2", "3.1"}}};
  return d;
}

}  // namespace merge::render::testing
