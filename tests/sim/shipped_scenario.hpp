#pragma once
// The shipped scenarios (scenarios/NAME) as the simulator tests load them.
#include <string>

#include "merge/scenario/scenario_io.hpp"

namespace merge::testing {

inline scenario::Scenario load_shipped(const std::string& name) {
  return scenario::load_scenario(std::string(MERGE_SOURCE_DIR) + "/scenarios/" + name);
}

/// With a coarser jerk step (1 m/s^3 by default), which keeps a closed loop short.
inline scenario::Scenario load_shipped_coarse(const std::string& name, double dj_mps3 = 1.0) {
  scenario::Scenario s = load_shipped(name);
  s.planner.lattice.dj_mps3 = dj_mps3;
  return s;
}

}  // namespace merge::testing
