#pragma once
// Helpers shared by the commands: argument parsing, scenario loading with --set overrides,
// parameter sweeps and output files.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario.hpp"
#include "merge/study/planner_config.hpp"

namespace merge::cli {

/// A bad command line (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A minimal parser: positional arguments and "--name value" / "--name=value" options.
struct ParsedArgs {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;  // name without "--", value
  /// The last value of an option, if given.
  std::optional<std::string> get(const std::string& name) const;
  /// Every value of a repeatable option, in order.
  std::vector<std::string> all(const std::string& name) const;
};
/// `valued`: options that take a value; `flags`: options without one. Anything else: UsageError.
ParsedArgs parse_args(const std::vector<std::string>& args, const std::vector<std::string>& valued,
                      const std::vector<std::string>& flags = {});

/// One override "key=value": key is a dotted path ("planner.lattice.dj_mps3", "vehicles.1.v_mps")
/// or a JSON pointer ("/planner/lattice/dj_mps3"); value is JSON (a number, true, "text", [..])
/// or else taken as a string.
struct Override {
  nlohmann::json::json_pointer pointer;
  nlohmann::json value;
  std::string text;  // "key=value" as given
};
/// Parses "key=value[,value...]" into one override a value (a sweep axis). A value that is valid
/// JSON as a whole (e.g. "[1,2]") is not split.
std::vector<Override> parse_set(const std::string& kv);

/// The --set options of a command that runs one configuration: one value each (a sweep is
/// refused with a UsageError naming `command`; batch is the command for sweeps).
std::vector<Override> single_overrides(const ParsedArgs& p, const std::string& command);

/// The cartesian product of the sweep axes (one empty combination when there are no axes).
std::vector<std::vector<Override>> sweep(const std::vector<std::string>& sets);

/// Loads a scenario file, applies the overrides to its JSON and validates the result.
/// Throws scenario::ScenarioError ("FILE: /pointer: reason").
scenario::Scenario load_with_overrides(const std::filesystem::path& file,
                                       const std::vector<Override>& overrides);

/// Writes text to `out`, atomically, or to stdout when `out` is empty or "-".
void write_output(const std::string& out, const std::string& text);

/// A --planners list (safe, dmdp, bounded, paper, idm, sumo); a UsageError names a bad item.
std::vector<study::PlannerConfig> planner_list(const std::string& list);

/// The median (the mean of the middle two of an even count); NaN when empty.
double median(std::vector<double> x);

/// Formats a number with `digits` decimals; "-" for NaN, "inf" for infinity.
std::string fixed(double x, int digits);

}  // namespace merge::cli
