#pragma once
// Writing runs and metrics: JSON (metrics, merge event and every step) and CSV (one row a step).
// NaN and infinite values are written as JSON null, and as empty CSV cells. Reading back the
// traffic of a run file, to replay it (replay_world.hpp).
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

/// The traffic of a run file written by run_to_json, to replay it (replay_world.hpp): the
/// scenario's name, the vehicles (the scenario's vehicle of the same id, else id, label and
/// length with the zones of the scenario's first vehicle, as the SUMO world gives them) and each
/// step's time and samples (l_m, v_mps; null: absent; the file has no acceleration: 0). The ego's
/// records are not read. `file` names the source in errors. Throws scenario::ScenarioError (file,
/// JSON pointer, reason).
Run recorded_traffic_from_json(const nlohmann::json& j, const scenario::Scenario& s,
                               const std::string& file);

/// A number for JSON: null when not finite.
nlohmann::json num(double x);

}  // namespace merge::sim
