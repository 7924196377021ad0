#pragma once
// The scenario's "traffic" block as JSON (docs/sumo.md). Refusals are ScenarioErrors naming the
// file, the field's JSON pointer and the reason, like the rest of the scenario format.
#include <string>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/traffic.hpp"

namespace merge::scenario {

/// Parses and validates a "traffic" block. `pointer_prefix` is the block's JSON pointer in its
/// document ("/traffic"); `file` names the document in errors. Unknown fields are refused.
/// Throws ScenarioError.
TrafficSpec traffic_from_json(const nlohmann::json& j, const std::string& pointer_prefix,
                              const std::string& file = "<json>");

/// Every field of the block (traffic_from_json(traffic_to_json(t)) == t).
nlohmann::json traffic_to_json(const TrafficSpec& t);

/// The loader's rules for a block built in code. Throws ScenarioError at pointer_prefix/field.
void validate_traffic(const TrafficSpec& t, const std::string& pointer_prefix,
                      const std::string& file = "<traffic>");

bool operator==(const TrafficSpec& a, const TrafficSpec& b);

}  // namespace merge::scenario
