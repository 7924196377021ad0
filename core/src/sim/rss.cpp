#include "merge/sim/rss.hpp"

#include <algorithm>

namespace merge::sim {

double rss_safe_distance_m(const scenario::RssParams& p, double v_rear_mps, double v_front_mps) {
  const double rho = p.response_time_s, a = p.accel_during_response_mps2;
  const double vr = std::max(0.0, v_rear_mps), vf = std::max(0.0, v_front_mps);
  const double v_after = vr + rho * a;
  const double d = vr * rho + 0.5 * a * rho * rho + v_after * v_after / (2.0 * p.min_brake_rear_mps2) -
                   vf * vf / (2.0 * p.max_brake_front_mps2);
  return std::max(0.0, d);
}

}  // namespace merge::sim
