#pragma once
// Where the other vehicles come from: the scenario's "traffic" block (docs/sumo.md). Plain data.
//
// engine "internal" (the default) is the project's own simulator: the scenario's listed vehicles
// follow their behaviours and nothing else is on the road. engine "sumo" runs the road in SUMO:
// flows of reactive vehicles on every main lane (car-following model IDM or Krauss, lane changes
// LC2013), the listed vehicles inserted at their positions and speeds, the ego on the ramp.
#include <cstdint>
#include <vector>

namespace merge::scenario {

enum class TrafficEngine { kInternal, kSumo };
enum class CarFollowModel { kIdm, kKrauss };

/// How flow vehicles enter the road: evenly spaced in time, or at random (a Bernoulli trial each
/// second with probability flow / 3600, SUMO's "probability" flows).
enum class Arrivals { kRegular, kRandom };

/// The desired speeds of the flow vehicles: a normal distribution cut to [min_mps, max_mps].
/// SUMO draws each vehicle's factor on the main road's limit (target_lane_speed_limit_mps).
struct SpeedDistribution {
  double mean_mps = 25.0;  // [m/s] > 0
  double dev_mps = 2.5;    // [m/s] >= 0
  double min_mps = 17.5;   // [m/s] >= 0, <= mean
  double max_mps = 32.5;   // [m/s] >= mean, > min
};

/// The flow vehicles' driver and vehicle (SUMO's vType attributes; defaults: SUMO's passenger car).
struct CarFollowing {
  CarFollowModel model = CarFollowModel::kIdm;
  double accel_mps2 = 2.6;             // [m/s^2] > 0
  double decel_mps2 = 4.5;             // [m/s^2] > 0, comfortable braking
  double emergency_decel_mps2 = 9.0;   // [m/s^2] >= decel, the physical limit
  double tau_s = 1.0;                  // [s] > 0, desired time headway
  double min_gap_m = 2.5;              // [m] >= 0, standstill gap
  double length_m = 5.0;               // [m] > 0
  double delta = 4.0;                  // [-] > 0, IDM acceleration exponent (IDM only)
  double sigma = 0.5;                  // [-] in [0, 1], Krauss driver imperfection (Krauss only)
};

/// Main-road drivers who open a gap for a merging ego: while the ego is on the acceleration lane,
/// its follower on the target lane adapts its headway to it (SUMO's openGap).
struct Cooperation {
  bool enabled = false;
  double time_gap_s = 1.5;       // [s] > 0, the headway the follower opens behind the ego
  double space_gap_m = 5.0;      // [m] >= 0, its standstill part
  double max_decel_mps2 = 2.0;   // [m/s^2] > 0, the follower brakes at most this much for it
};

struct TrafficSpec {
  TrafficEngine engine = TrafficEngine::kInternal;
  int main_lanes = 2;                        // lanes of the main road, target lane included, >= 1
  std::vector<double> lane_flows_vph{600.0, 600.0};  // [veh/h] >= 0, one a main lane, the
                                                     // target (rightmost) lane first
  Arrivals arrivals = Arrivals::kRegular;
  SpeedDistribution speed;
  CarFollowing car_following;
  Cooperation cooperation;
  std::int64_t seed = 1;                     // SUMO's random seed, in [0, 2^31 - 1]
  double warmup_s = 60.0;                    // [s] >= 0, traffic runs this long before t = 0
  double step_s = 0.1;                       // [s] SUMO's step length, in (0, 1]

  double total_flow_vph() const {
    double q = 0;
    for (const double f : lane_flows_vph) q += f;
    return q;
  }
};

const char* to_string(TrafficEngine e);   // "internal", "sumo"
const char* to_string(CarFollowModel m);  // "idm", "krauss"
const char* to_string(Arrivals a);        // "regular", "random"

}  // namespace merge::scenario
