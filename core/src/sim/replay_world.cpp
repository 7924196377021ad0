#include "merge/sim/replay_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace merge::sim {

namespace {

std::string seconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g s", t_s);
  return buf;
}

// Throws std::invalid_argument when the recording cannot be replayed in `s`.
void check_recording(const scenario::Scenario& s, const Run& recorded,
                     std::size_t vehicle_count) {
  const std::string what = "the recorded run";
  if (recorded.steps.empty()) throw std::invalid_argument(what + " has no steps");
  if (recorded.scenario_name != s.name)
    throw std::invalid_argument(what + " is of scenario '" + recorded.scenario_name +
                                "', not of '" + s.name + "'");
  const double T = s.planner.control_period_s;
  const double tolerance_s = 1e-9 * std::max(1.0, recorded.steps.back().t_s);
  for (std::size_t k = 0; k < recorded.steps.size(); ++k) {
    const StepRecord& r = recorded.steps[k];
    const std::string step = what + ": step " + std::to_string(k);
    if (!(std::abs(r.t_s - static_cast<double>(k) * T) <= tolerance_s)) {
      const std::string period =
          k > 0 ? seconds(r.t_s - recorded.steps[k - 1].t_s) : "t = " + seconds(r.t_s);
      throw std::invalid_argument(step + " is at t = " + seconds(r.t_s) + " (" + period +
                                  "), not every planner.control_period_s = " + seconds(T) +
                                  " of scenario '" + s.name + "'");
    }
    if (r.vehicles.size() != vehicle_count)
      throw std::invalid_argument(step + " has " + std::to_string(r.vehicles.size()) +
                                  " vehicle samples, the run has " +
                                  std::to_string(vehicle_count) + " vehicles");
  }
}

/// The recorded vehicles at each step, the ego exactly as commanded.
class ReplayWorld final : public World {
 public:
  ReplayWorld(const scenario::Scenario& s, const Run& recorded)
      : vehicles_(run_vehicles(recorded, s)), ego_{s.ego.a_mps2, s.ego.v_mps, s.ego.l_m} {
    check_recording(s, recorded, vehicles_.size());
    samples_.reserve(recorded.steps.size());
    for (const StepRecord& r : recorded.steps) samples_.push_back(r.vehicles);
  }
  Observation start() override { return observe(); }
  Observation advance(const EgoMotion& m) override {
    if (k_ + 1 >= samples_.size())
      throw std::out_of_range("the replayed recording ends at its step " +
                              std::to_string(samples_.size() - 1));
    ++k_;
    ego_ = m.next;
    return observe();
  }
  const std::vector<scenario::Vehicle>& vehicles() const override { return vehicles_; }
  std::optional<std::vector<VehicleSample>> foresee(int periods) const override {
    const std::size_t k = k_ + static_cast<std::size_t>(periods);
    if (periods < 1 || k >= samples_.size()) return std::nullopt;
    return samples_[k];
  }

 private:
  Observation observe() const {
    Observation o;
    o.ego = ego_;
    o.vehicles = samples_[k_];
    o.last = k_ + 1 == samples_.size();
    return o;
  }
  std::vector<scenario::Vehicle> vehicles_;
  std::vector<std::vector<VehicleSample>> samples_;
  std::size_t k_ = 0;
  EgoKinematics ego_;
};

}  // namespace

std::unique_ptr<World> replay_world(const scenario::Scenario& s, const Run& recorded) {
  return std::make_unique<ReplayWorld>(s, recorded);
}

}  // namespace merge::sim
