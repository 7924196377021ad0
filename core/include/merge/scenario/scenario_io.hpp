#pragma once
// Reading and writing scenario files (JSON, format in docs/scenario-format.md).
// Loading validates everything and refuses unknown fields; a refusal names the file, the field
// (as a JSON pointer) and the reason: "FILE: /vehicles/1/v_mps: must be >= 0, got -3".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario.hpp"

namespace merge::scenario {

/// A speed above the one another field allows: that field and both speeds, so that an editor
/// can tell them in the unit it shows (the reason gives m/s and km/h).
struct SpeedBound {
  std::string pointer;  // the field that sets the limit ("/planner/lattice/v_cap_mps", "/speed_limit")
  double limit_mps = 0, got_mps = 0;
  std::string limit_name;  // "" where `pointer` names it, else what the limit is ("the speed
                           // limit at the ego's position, v_max(0 m)")
};

/// A refused scenario: the JSON pointer of the offending field and why.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string pointer, std::string reason,
                std::optional<SpeedBound> bound = std::nullopt);
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }  // "" for the whole document
  const std::string& reason() const { return reason_; }
  const std::optional<SpeedBound>& bound() const { return bound_; }  // a speed over a limit

 private:
  std::string file_, pointer_, reason_;
  std::optional<SpeedBound> bound_;
};

/// Parses and validates a scenario from JSON. `file` only names the source in errors.
/// Throws ScenarioError.
Scenario scenario_from_json(const nlohmann::json& j, const std::string& file = "<json>");

/// The scenario as JSON (every field written; scenario_from_json(to_json(s)) == s).
nlohmann::json scenario_to_json(const Scenario& s);

/// Scenario files larger than this are refused before they are read (the shipped ones are ~3 kB).
inline constexpr std::uintmax_t kMaxScenarioFileBytes = 16u << 20;

/// Reads a file as JSON without validating it as a scenario: refuses missing and non-regular
/// files, files over kMaxScenarioFileBytes and invalid JSON (the parser's message, with bytes
/// outside printable ASCII shown as \xNN). Throws ScenarioError with an empty pointer.
nlohmann::json load_scenario_json(const std::filesystem::path& path);

/// Reads and validates a file. Throws ScenarioError (also for unreadable files and bad JSON).
Scenario load_scenario(const std::filesystem::path& path);

/// Validates a scenario built in code (the same rules as the loader). Throws ScenarioError.
void validate_scenario(const Scenario& s, const std::string& file = "<scenario>");

/// Writes `text` to `path` atomically: a new temporary file `.NAME.tmpNNN` in the same folder,
/// written, fsynced, then renamed over `path` (and the folder fsynced). Readers see the old or
/// the new complete content, never a mix. Throws std::runtime_error on failure, leaving no
/// partial file. A process killed during the call (SIGKILL, power cut) leaves the target intact
/// but may leave its `.NAME.tmpNNN` file behind (docs/hardening.md).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Saves the scenario as pretty JSON, atomically.
void save_scenario(const Scenario& s, const std::filesystem::path& path);

/// Deep equality of scenarios (every field, exact doubles).
bool operator==(const Scenario& a, const Scenario& b);

}  // namespace merge::scenario
