#pragma once
// A batch sweep split into shards: the K-th of N disjoint slices of the expanded runs, the
// identity of a sweep, the partial results ("parts") that shards write, and their merge into the
// rows of the unsharded summary. Plain data and free functions; docs/cluster.md shows the use.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/summary.hpp"

namespace merge::cli {

/// Checked fields of a JSON object `j` found at JSON pointer `at` in `file`: a missing field or
/// one of another type throws scenario::ScenarioError(file, at/key, reason).
const nlohmann::json& json_field(const nlohmann::json& j, const std::string& at, const char* key,
                                 bool (nlohmann::json::*is)() const, const char* type,
                                 const std::string& file);
std::string json_string_field(const nlohmann::json& j, const std::string& at, const char* key,
                              const std::string& file);
std::size_t json_count_field(const nlohmann::json& j, const std::string& at, const char* key,
                             const std::string& file);
/// Reads a JSON file; ScenarioError(file, "", reason) when it cannot be read or parsed.
nlohmann::json read_json_file(const std::filesystem::path& path);

/// Shard K of N (1 <= index <= count), as "K/N" on the command line.
struct ShardSpec {
  std::size_t index = 1;
  std::size_t count = 1;
};
/// Parses "K/N"; a UsageError says what is wrong.
ShardSpec parse_shard(const std::string& text);
std::string shard_text(ShardSpec s);
/// The shard (1-based) of run `index` (0-based, in the sweep's stable order) among `count`
/// shards: the runs are dealt in rounds of `count`, round r starting at shard r mod count + 1,
/// that is shard ((index + index / count) mod count) + 1. The shards are disjoint, cover every
/// run and their sizes differ by at most one; a run pattern that repeats with a period that
/// divides the shard count (dmdp, idm, dmdp, idm... over 4 shards) is spread over all shards
/// rather than sending each kind of run to the same ones.
std::size_t shard_of(std::size_t index, std::size_t count);
/// The 0-based indices of the runs of shard `s` among `runs` runs, in increasing order.
std::vector<std::size_t> shard_runs(std::size_t runs, ShardSpec s);
/// A number of shards (--tasks), >= 1. UsageError.
std::size_t parse_shard_count(const std::string& text);
/// A list of shard numbers "2,5-7" among `count` shards, sorted, without repeats. UsageError.
std::vector<std::size_t> parse_shard_list(const std::string& list, std::size_t count);

/// The 128-bit FNV-1a hash of the bytes as 32 hex digits (stable across platforms and runs; it
/// tells sweeps apart, it is no defence against a forged part).
std::string fnv1a_128_hex(std::string_view bytes);

/// What identifies one run of a sweep: its key "FILE | OVERRIDES | PLANNER" (the summary's
/// columns) and its effective input (the scenario after the overrides, as canonical JSON).
struct RunIdentity {
  std::string key;
  std::string input;
};
std::string run_key(const std::string& file, const std::string& overrides,
                    const std::string& planner);
/// The sweep's identity: the hash of every run's key and input, in order.
std::string sweep_hash(const std::vector<RunIdentity>& runs);

/// One run in a part: its index in the sweep, its key, its summary row, and whether it failed
/// (the batch exit status 1) with the planner's refusal, if any.
struct PartRun {
  std::size_t index = 0;
  std::string key;
  JsonSummaryRow row;
  bool failed = false;
  std::string error;
};
/// A shard's partial result.
struct BatchPart {
  std::string sweep_hash;
  std::size_t sweep_runs = 0;
  ShardSpec shard;
  std::vector<PartRun> runs;
};
nlohmann::json part_to_json(const BatchPart& part);
/// Validates every field; throws scenario::ScenarioError(file, JSON pointer, reason).
BatchPart part_from_json(const nlohmann::json& j, const std::string& file);
/// Reads and validates a part file (ScenarioError for an unreadable file or bad JSON too).
BatchPart load_part(const std::filesystem::path& path);

struct NamedPart {
  std::string file;
  BatchPart part;
};
/// The runs of all parts in sweep order. Refuses (ScenarioError naming the file, the field and
/// the reason) a part of another sweep, a run given twice and runs that no part holds.
std::vector<PartRun> merge_parts(const std::vector<NamedPart>& parts);
/// Loads the part files and merges them.
std::vector<PartRun> merge_part_files(const std::vector<std::filesystem::path>& files);

/// The summary rows of the runs, in their order.
std::vector<JsonSummaryRow> summary_rows(const std::vector<PartRun>& runs);
bool any_failed(const std::vector<PartRun>& runs);
/// The safety tally (docs/safety.md), one line: unsafe runs and why, runs that used a fallback.
std::string tally_line(const std::vector<PartRun>& runs);

}  // namespace merge::cli
