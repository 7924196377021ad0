#pragma once
// Writing runs and metrics: JSON (metrics, merge event and every step) and CSV (one row a step).
// NaN and infinite values are written as JSON null, and as empty CSV cells.
#include <string>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario.hpp"
#include "merge/sim/metrics.hpp"
#include "merge/sim/simulator.hpp"

namespace merge::sim {

/// The surrogate safety measures as a JSON object (the keys of docs/simulation.md).
nlohmann::json safety_to_json(const SafetyMeasures& q);

/// The metrics as a JSON object (the keys of docs/simulation.md; "safety" holds safety_to_json).
nlohmann::json metrics_to_json(const Metrics& m);

/// The whole run: {"scenario", "planner", "end_reason", "error", "merge", "metrics", "vehicles",
/// "steps": [{t_s, a_mps2, v_mps, l_m, j_mps3, v_max_mps, merged, in_prohibited, in_caution,
/// collision_with, planned, feasible, decision, plan_ms, states, vehicles: [{l_m, v_mps}]}]}.
nlohmann::json run_to_json(const Run& run, const scenario::Scenario& s, const Metrics& m);

/// One header row, then one row a step: t_s,a_mps2,v_mps,l_m,j_mps3,v_max_mps,merged,
/// in_prohibited,in_caution,feasible,plan_ms,states, then <id>_l_m,<id>_v_mps for every vehicle.
std::string run_to_csv(const Run& run, const scenario::Scenario& s);

/// A number for JSON: null when not finite.
nlohmann::json num(double x);

}  // namespace merge::sim
