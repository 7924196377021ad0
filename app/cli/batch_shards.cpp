#include "cli/batch_shards.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>

#include "cli/common.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/run_io.hpp"

namespace merge::cli {

namespace {
using scenario::ScenarioError;
using json = nlohmann::json;

constexpr const char* kPartFormat = "merge-studio batch part";
constexpr int kPartVersion = 1;

// A positive decimal number of at most 9 digits, or 0 when `text` is not one.
std::size_t parse_count(const std::string& text) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    return 0;
  return std::stoul(text);
}

// The metrics must have the keys and the nesting of metrics_to_json, nothing more or less.
void check_metrics(const json& m, const json& expected, const std::string& at,
                   const std::string& file) {
  if (!m.is_object()) throw ScenarioError(file, at, "must be an object");
  for (auto it = expected.begin(); it != expected.end(); ++it) {
    const std::string key = at + "/" + it.key();
    if (!m.contains(it.key())) throw ScenarioError(file, key, "missing");
    const json& want = it.value();
    const json& got = m.at(it.key());
    if (want.is_object()) check_metrics(got, want, key, file);
    else if (want.is_boolean() && !got.is_boolean()) throw ScenarioError(file, key, "must be true or false");
    else if (want.is_string() && !got.is_string()) throw ScenarioError(file, key, "must be a string");
    else if (want.is_number_integer() && !got.is_number_integer())
      throw ScenarioError(file, key, "must be an integer");
    else if ((want.is_number_float() || want.is_null()) && !got.is_number() && !got.is_null())
      throw ScenarioError(file, key, "must be a number or null");
  }
  for (auto it = m.begin(); it != m.end(); ++it)
    if (!expected.contains(it.key())) throw ScenarioError(file, at + "/" + it.key(), "unknown field");
}

PartRun run_from_json(const json& r, const std::string& at, const BatchPart& part,
                      const std::string& file) {
  static const json kMetricKeys = sim::metrics_to_json(sim::Metrics{});
  if (!r.is_object()) throw ScenarioError(file, at, "must be an object");
  PartRun run;
  run.index = json_count_field(r, at, "index", file);
  if (run.index >= part.sweep_runs)
    throw ScenarioError(file, at + "/index", "run " + std::to_string(run.index) +
                                                 " is outside the sweep of " +
                                                 std::to_string(part.sweep_runs) + " runs");
  if (shard_of(run.index, part.shard.count) != part.shard.index)
    throw ScenarioError(file, at + "/index", "run " + std::to_string(run.index) +
                                                 " does not belong to shard " +
                                                 shard_text(part.shard));
  run.key = json_string_field(r, at, "key", file);
  run.row.file = json_string_field(r, at, "file", file);
  run.row.scenario = json_string_field(r, at, "scenario", file);
  run.row.planner = json_string_field(r, at, "planner", file);
  run.row.overrides = json_string_field(r, at, "overrides", file);
  if (run.key != run_key(run.row.file, run.row.overrides, run.row.planner))
    throw ScenarioError(file, at + "/key", "does not match the run's file, overrides and planner");
  run.failed = json_field(r, at, "failed", &json::is_boolean, "true or false", file).get<bool>();
  run.error = json_string_field(r, at, "error", file);
  check_metrics(json_field(r, at, "metrics", &json::is_object, "an object", file), kMetricKeys,
                at + "/metrics", file);
  run.row.metrics = r.at("metrics");
  return run;
}

// "the parts miss 12 of the 48 runs (2, 6, ...): no part for shard 3/4".
std::string missing_runs_message(const std::vector<NamedPart>& parts,
                                 const std::vector<std::size_t>& missing) {
  std::string text = "the parts miss " + std::to_string(missing.size()) + " of the " +
                     std::to_string(parts.front().part.sweep_runs) + " runs (";
  for (std::size_t i = 0; i < missing.size() && i < 10; ++i)
    text += (i ? ", " : "") + std::to_string(missing[i]);
  text += missing.size() > 10 ? ", ...)" : ")";
  const std::size_t count = parts.front().part.shard.count;
  std::vector<bool> present(count + 1, false);
  for (const auto& p : parts) {
    if (p.part.shard.count != count) return text;  // shards of different splits: no hint
    present[p.part.shard.index] = true;
  }
  std::string absent;
  for (std::size_t k = 1; k <= count; ++k)
    if (!present[k]) absent += (absent.empty() ? "" : ", ") + shard_text({k, count});
  return text + (absent.empty() ? "" : ": no part for shard " + absent);
}
}  // namespace

const json& json_field(const json& j, const std::string& at, const char* key,
                       bool (json::*is)() const, const char* type, const std::string& file) {
  if (!j.contains(key)) throw ScenarioError(file, at + "/" + key, "missing");
  const json& v = j.at(key);
  if (!(v.*is)()) throw ScenarioError(file, at + "/" + key, std::string("must be ") + type);
  return v;
}

std::string json_string_field(const json& j, const std::string& at, const char* key,
                              const std::string& file) {
  return json_field(j, at, key, &json::is_string, "a string", file).get<std::string>();
}

std::size_t json_count_field(const json& j, const std::string& at, const char* key,
                             const std::string& file) {
  const json& v = json_field(j, at, key, &json::is_number_integer, "a non-negative integer", file);
  if (!v.is_number_unsigned() && v.get<std::int64_t>() < 0)
    throw ScenarioError(file, at + "/" + key, "must be a non-negative integer");
  return v.get<std::size_t>();
}

json read_json_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in || !std::filesystem::is_regular_file(path))
    throw ScenarioError(file, "", "cannot open the file for reading");
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw ScenarioError(file, "", std::string("not valid JSON: ") + e.what());
  }
}

ShardSpec parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const std::size_t k = slash == std::string::npos ? 0 : parse_count(text.substr(0, slash));
  const std::size_t n = slash == std::string::npos ? 0 : parse_count(text.substr(slash + 1));
  if (k == 0 || n == 0 || k > n)
    throw UsageError("--shard wants K/N with 1 <= K <= N (e.g. 2/4), got '" + text + "'");
  return {k, n};
}

std::string shard_text(ShardSpec s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

std::size_t shard_of(std::size_t index, std::size_t count) {
  return (index % count + index / count % count) % count + 1;
}

std::vector<std::size_t> shard_runs(std::size_t runs, ShardSpec s) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < runs; ++i)
    if (shard_of(i, s.count) == s.index) out.push_back(i);
  return out;
}

std::size_t parse_shard_count(const std::string& text) {
  const std::size_t n = parse_count(text);
  if (n == 0) throw UsageError("--tasks wants a number of shards >= 1, got '" + text + "'");
  return n;
}

std::vector<std::size_t> parse_shard_list(const std::string& list, std::size_t count) {
  std::vector<std::size_t> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    const std::size_t a = parse_count(item.substr(0, dash));
    const std::size_t b = dash == std::string::npos ? a : parse_count(item.substr(dash + 1));
    if (a == 0 || b < a || b > count)
      throw UsageError("--only-shards wants shard numbers in 1.." + std::to_string(count) +
                       " like 2,5-7, got '" + item + "' in '" + list + "'");
    for (std::size_t k = a; k <= b; ++k) out.push_back(k);
    start = comma + 1;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string fnv1a_128_hex(std::string_view bytes) {
  __extension__ using u128 = unsigned __int128;
  const u128 prime = (u128{1} << 88) + 0x13B;
  u128 h = (u128{0x6c62272e07bb0142ULL} << 64) | 0x62b821756295c58dULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= prime;
  }
  static const char* hex = "0123456789abcdef";
  std::string out(32, '0');
  for (int i = 31; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = hex[h & 15];
  return out;
}

std::string run_key(const std::string& file, const std::string& overrides,
                    const std::string& planner) {
  return file + " | " + overrides + " | " + planner;
}

std::string sweep_hash(const std::vector<RunIdentity>& runs) {
  // Each field is preceded by its length, so no two different run lists give the same text.
  std::string text = std::string(kPartFormat) + " " + std::to_string(kPartVersion) + "\n";
  for (const auto& r : runs) {
    text += std::to_string(r.key.size()) + ":" + r.key + "\n";
    text += std::to_string(r.input.size()) + ":" + r.input + "\n";
  }
  return fnv1a_128_hex(text);
}

json part_to_json(const BatchPart& part) {
  json runs = json::array();
  for (const auto& r : part.runs)
    runs.push_back({{"index", r.index}, {"key", r.key}, {"file", r.row.file},
                    {"scenario", r.row.scenario}, {"planner", r.row.planner},
                    {"overrides", r.row.overrides}, {"failed", r.failed}, {"error", r.error},
                    {"metrics", r.row.metrics}});
  return {{"format", kPartFormat},
          {"version", kPartVersion},
          {"sweep", {{"hash", part.sweep_hash}, {"runs", part.sweep_runs}}},
          {"shard", {{"index", part.shard.index}, {"count", part.shard.count}}},
          {"runs", runs}};
}

BatchPart part_from_json(const json& j, const std::string& file) {
  if (!j.is_object()) throw ScenarioError(file, "", "not a batch part (a JSON object)");
  if (json_string_field(j, "", "format", file) != kPartFormat)
    throw ScenarioError(file, "/format", std::string("must be \"") + kPartFormat + "\"");
  if (json_count_field(j, "", "version", file) != kPartVersion)
    throw ScenarioError(file, "/version", "must be " + std::to_string(kPartVersion));
  BatchPart part;
  const json& sweep = json_field(j, "", "sweep", &json::is_object, "an object", file);
  part.sweep_hash = json_string_field(sweep, "/sweep", "hash", file);
  part.sweep_runs = json_count_field(sweep, "/sweep", "runs", file);
  const json& shard = json_field(j, "", "shard", &json::is_object, "an object", file);
  part.shard = {json_count_field(shard, "/shard", "index", file),
                json_count_field(shard, "/shard", "count", file)};
  if (part.shard.count == 0 || part.shard.index == 0 || part.shard.index > part.shard.count)
    throw ScenarioError(file, "/shard", "must have 1 <= index <= count");
  const json& runs = json_field(j, "", "runs", &json::is_array, "an array", file);
  for (std::size_t i = 0; i < runs.size(); ++i)
    part.runs.push_back(run_from_json(runs[i], "/runs/" + std::to_string(i), part, file));
  if (part.runs.size() != shard_runs(part.sweep_runs, part.shard).size())
    throw ScenarioError(file, "/runs", "holds " + std::to_string(part.runs.size()) +
                                           " runs, shard " + shard_text(part.shard) + " of " +
                                           std::to_string(part.sweep_runs) + " has " +
                                           std::to_string(shard_runs(part.sweep_runs, part.shard).size()));
  return part;
}

BatchPart load_part(const std::filesystem::path& path) {
  return part_from_json(read_json_file(path), path.string());
}

std::vector<PartRun> merge_parts(const std::vector<NamedPart>& parts) {
  if (parts.empty()) throw UsageError("batch-merge wants at least one part");
  const NamedPart& first = parts.front();
  std::map<std::size_t, std::pair<const PartRun*, const std::string*>> by_index;
  for (const auto& [file, part] : parts) {
    if (part.sweep_hash != first.part.sweep_hash || part.sweep_runs != first.part.sweep_runs)
      throw ScenarioError(file, "/sweep", "from another sweep (" + part.sweep_hash + ", " +
                                              std::to_string(part.sweep_runs) + " runs) than " +
                                              first.file + " (" + first.part.sweep_hash + ", " +
                                              std::to_string(first.part.sweep_runs) + " runs)");
    for (std::size_t i = 0; i < part.runs.size(); ++i) {
      const auto [it, fresh] = by_index.try_emplace(part.runs[i].index, &part.runs[i], &file);
      if (!fresh)
        throw ScenarioError(file, "/runs/" + std::to_string(i) + "/index",
                            "run " + std::to_string(part.runs[i].index) + " (" + part.runs[i].key +
                                ") is also in " + *it->second.second);
    }
  }
  std::vector<PartRun> out;
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < first.part.sweep_runs; ++i) {
    const auto it = by_index.find(i);
    if (it != by_index.end()) out.push_back(*it->second.first);
    else missing.push_back(i);
  }
  if (!missing.empty()) throw UsageError(missing_runs_message(parts, missing));
  return out;
}

std::vector<PartRun> merge_part_files(const std::vector<std::filesystem::path>& files) {
  std::vector<NamedPart> parts;
  for (const auto& f : files) parts.push_back({f.string(), load_part(f)});
  return merge_parts(parts);
}

std::vector<JsonSummaryRow> summary_rows(const std::vector<PartRun>& runs) {
  std::vector<JsonSummaryRow> rows;
  rows.reserve(runs.size());
  for (const auto& r : runs) rows.push_back(r.row);
  return rows;
}

bool any_failed(const std::vector<PartRun>& runs) {
  return std::any_of(runs.begin(), runs.end(), [](const PartRun& r) { return r.failed; });
}

std::string tally_line(const std::vector<PartRun>& runs) {
  int unsafe = 0, prohibited = 0, lane_end = 0, collisions = 0, fell_back = 0;
  for (const auto& r : runs) {
    const json& m = r.row.metrics;
    const json& q = m.at("safety");
    unsafe += q.at("unsafe").get<bool>();
    prohibited += q.at("prohibited_steps_before_merge").get<int>() > 0;
    lane_end += m.at("lane_end_violation").get<bool>();
    collisions += q.at("collision").get<bool>();
    fell_back += m.at("fallbacks").get<int>() > 0;
  }
  return "batch: " + std::to_string(runs.size()) + " runs, " + std::to_string(unsafe) +
         " unsafe (" + std::to_string(prohibited) + " entered a prohibited zone before the merge, " +
         std::to_string(lane_end) + " reached the lane end unmerged, " +
         std::to_string(collisions) + " collided), " + std::to_string(fell_back) +
         " used a fallback\n";
}

}  // namespace merge::cli
