#include "cli/slurm_jobs.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>

#include "cli/batch_shards.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace merge::cli {

namespace {
namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kManifestFormat = "merge-studio slurm sweep";
constexpr int kManifestVersion = 1;

// The words quoted for sh, separated by spaces.
std::string shell_words(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) {
    if (!s.empty()) s += ' ';
    s += shell_quote(w);
  }
  return s;
}

struct ProgramResult {
  int status = -1;  // the exit status, -1 when it could not run or died of a signal
  std::string output;
};

// Runs argv[0] (found on PATH) with its standard output and error captured.
ProgramResult run_program(const std::vector<std::string>& argv) {
  const std::string command = shell_words(argv);
  ProgramResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool on_path(const std::string& program) {
  return run_program({"sh", "-c", "command -v " + shell_quote(program)}).status == 0;
}

std::string join(const std::vector<std::size_t>& v, const char* sep) {
  std::string s;
  for (const auto x : v) {
    if (!s.empty()) s += sep;
    s += std::to_string(x);
  }
  return s;
}

// "Submitted" job id from `sbatch --parsable` ("123" or "123;cluster").
std::string sbatch(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  const ProgramResult r = run_program(argv);
  std::string id = r.output.substr(0, r.output.find_first_of(";\n"));
  if (r.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch failed (exit " + std::to_string(r.status) + "): " + r.output);
  return id;
}

std::vector<std::size_t> all_shards(std::size_t n) {
  std::vector<std::size_t> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = k + 1;
  return v;
}

std::string program_path() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the merge-studio program: " + ec.message());
  return self.string();
}

std::vector<std::string> manifest_jobs(const SweepManifest& m) {
  std::vector<std::string> jobs;
  for (const auto& sub : m.submissions) jobs.insert(jobs.end(), {sub.array_job, sub.merge_job});
  return jobs;
}

// The manifest of an earlier submission in `dir` for the same sweep, or none. Refuses a
// directory that holds another sweep, or that is still running a part of this one.
std::optional<SweepManifest> earlier_submission(const SlurmRequest& q, const SweepInfo& sweep) {
  const fs::path file = manifest_path(q.dir);
  if (!fs::exists(file)) {
    if (!q.only.empty())
      throw UsageError("--only-shards re-submits shards of a sweep submitted to --dir, but " +
                       file.string() + " does not exist");
    return std::nullopt;
  }
  SweepManifest m = manifest_from_json(read_json_file(file), file.string());
  if (m.sweep.hash != sweep.hash || m.sweep.shards != sweep.shards)
    throw scenario::ScenarioError(
        file.string(), "/sweep",
        "holds another sweep (" + m.sweep.hash + " in " + std::to_string(m.sweep.shards) +
            " shards; this one is " + sweep.hash + " in " + std::to_string(sweep.shards) +
            "): give another --dir, or the same arguments and --tasks");
  for (const auto& s : shard_statuses(m, q.dir, job_states(manifest_jobs(m))))
    if (s.phase == ShardPhase::kPending || s.phase == ShardPhase::kRunning)
      throw UsageError("shard " + std::to_string(s.shard) + " of the sweep in " + q.dir.string() +
                       " is still " + phase_name(s.phase) + " (job " + s.job +
                       "): wait for it or scancel it before re-submitting");
  return m;
}

void write_directory(const SweepManifest& m, const fs::path& dir) {
  for (const char* sub : {"jobs", "parts", "logs"}) fs::create_directories(dir / sub);
  scenario::write_file_atomically(dir / "jobs" / "shards.sh", shard_script(m, dir));
  scenario::write_file_atomically(dir / "jobs" / "merge.sh", merge_script(m, dir));
}

std::vector<std::string> common_options(const SweepManifest& m) {
  std::vector<std::string> o;
  if (!m.partition.empty()) o.push_back("--partition=" + m.partition);
  if (!m.time_limit.empty()) o.push_back("--time=" + m.time_limit);
  return o;
}

SweepManifest::Submission submit_jobs(const SweepManifest& m, const fs::path& dir,
                                      const std::vector<std::size_t>& shards) {
  std::vector<std::string> array = {"--job-name=merge-studio-shards",
                                    "--array=" + join(shards, ","),
                                    "--output=" + (dir / "logs" / "shard-%a.log").string()};
  const auto common = common_options(m);
  array.insert(array.end(), common.begin(), common.end());
  array.push_back((dir / "jobs" / "shards.sh").string());
  SweepManifest::Submission sub;
  sub.shards = shards;
  sub.array_job = sbatch(array);
  // The merge runs only when every task succeeded; a failed task cancels it.
  std::vector<std::string> merge = {"--job-name=merge-studio-merge",
                                    "--dependency=afterok:" + sub.array_job,
                                    "--kill-on-invalid-dep=yes",
                                    "--output=" + (dir / "logs" / "merge-%j.log").string()};
  merge.insert(merge.end(), common.begin(), common.end());
  merge.push_back((dir / "jobs" / "merge.sh").string());
  try {
    sub.merge_job = sbatch(merge);
  } catch (const std::exception&) {
    run_program({"scancel", sub.array_job});  // no shards without their merge
    throw;
  }
  return sub;
}

bool job_active(const std::optional<std::map<std::string, JobState>>& states,
                const std::string& job) {
  if (!states) return false;
  const auto it = states->find(job);
  if (it == states->end()) return false;
  const std::string& st = it->second.state;
  return st == "PENDING" || st == "RUNNING" || st == "COMPLETING" || st == "CONFIGURING";
}

bool active(ShardPhase p) { return p == ShardPhase::kPending || p == ShardPhase::kRunning; }

// "merge-studio batch ARGS --slurm --dir DIR --tasks N --only-shards LIST"
std::string resubmit_command(const SweepManifest& m, const fs::path& dir,
                             const std::vector<std::size_t>& shards) {
  std::string c = "merge-studio batch " + shell_words(m.sweep.arguments);
  c += " --slurm --dir " + shell_quote(dir.string()) + " --tasks " + std::to_string(m.sweep.shards);
  if (m.summary != "summary.csv") c += " --out " + shell_quote(m.summary);
  if (!m.partition.empty()) c += " --partition " + shell_quote(m.partition);
  if (!m.time_limit.empty()) c += " --time-limit " + shell_quote(m.time_limit);
  return c + " --only-shards " + join(shards, ",");
}

// "2 done, 1 running, 1 pending"
std::string phase_counts(const std::vector<ShardStatus>& statuses) {
  std::map<std::string, int> counts;
  for (const auto& s : statuses) ++counts[phase_name(s.phase)];
  std::string line;
  for (const auto& [phase, n] : counts) {
    if (!line.empty()) line += ", ";
    line += std::to_string(n) + " " + phase;
  }
  return line;
}

std::vector<std::size_t> failed_shards(const std::vector<ShardStatus>& statuses) {
  std::vector<std::size_t> failed;
  for (const auto& s : statuses)
    if (s.phase == ShardPhase::kFailed) failed.push_back(s.shard);
  return failed;
}

void report_failed(const SweepManifest& m, const fs::path& dir,
                   const std::vector<ShardStatus>& statuses) {
  for (const auto& s : statuses)
    if (s.phase == ShardPhase::kFailed)
      std::cerr << "shard " << s.shard << "/" << m.sweep.shards << " failed (job " << s.job
                << ": " << s.detail << "), log " << (dir / "logs").string() << "/shard-"
                << s.shard << ".log\n";
  std::cerr << "re-submit the failed shards alone with:\n  "
            << resubmit_command(m, dir, failed_shards(statuses)) << "\n";
}

// Merges the parts on disk as the merge job did and prints the summary it wrote.
int print_summary(const SweepManifest& m, const fs::path& dir) {
  std::vector<fs::path> parts;
  for (std::size_t k = 1; k <= m.sweep.shards; ++k) parts.push_back(part_path(dir, k, m.sweep.shards));
  const std::vector<PartRun> runs = merge_part_files(parts);
  const fs::path summary = dir / m.summary;
  std::ifstream in(summary, std::ios::binary);
  if (!in)
    throw std::runtime_error("the merge job " + m.submissions.back().merge_job + " wrote no " +
                             summary.string() + ": see " + (dir / "logs").string() + "/merge-" +
                             m.submissions.back().merge_job + ".log");
  std::cout << in.rdbuf() << std::flush;
  std::cerr << tally_line(runs);
  return any_failed(runs) ? kExitFailed : kExitOk;
}

// Waits until no shard is pending or running, then for the merge job; prints the summary.
int wait_for_sweep(const SweepManifest& m, const fs::path& dir) {
  const SweepManifest::Submission& last = m.submissions.back();
  std::string seen;
  for (int unanswered = 0;; std::this_thread::sleep_for(std::chrono::milliseconds(500))) {
    const auto states = job_states(manifest_jobs(m));
    // A busy controller may not answer for a while; 30 s without an answer ends the wait.
    if (!states) {
      if (++unanswered < 60) continue;
      throw std::runtime_error("squeue does not answer; the jobs go on: merge-studio batch-status " +
                               shell_quote(dir.string()));
    }
    unanswered = 0;
    const auto statuses = shard_statuses(m, dir, states);
    if (const std::string line = phase_counts(statuses); line != seen)
      std::cerr << "shards: " << (seen = line) << "\n";
    const bool any_active = std::any_of(statuses.begin(), statuses.end(),
                                        [](const ShardStatus& s) { return active(s.phase); });
    if (!any_active && !failed_shards(statuses).empty()) {
      report_failed(m, dir, statuses);
      return kExitFailed;
    }
    if (!any_active && !job_active(states, last.merge_job)) break;
  }
  return print_summary(m, dir);
}
}  // namespace

bool valid_time_limit(const std::string& t) {
  static const std::regex kTime(
      "[0-9]+(:[0-9]{1,2}){0,2}|[0-9]+-[0-9]+(:[0-9]{1,2}){0,2}|UNLIMITED|INFINITE");
  return std::regex_match(t, kTime);
}

fs::path manifest_path(const fs::path& dir) { return dir / "sweep.json"; }

fs::path part_path(const fs::path& dir, std::size_t shard, std::size_t shards) {
  return dir / "parts" / ("shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".json");
}

std::string shell_quote(const std::string& word) {
  if (!word.empty() &&
      word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
                             "@%_+=:,./-") == std::string::npos)
    return word;
  std::string q = "'";
  for (const char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

json manifest_to_json(const SweepManifest& m) {
  json subs = json::array();
  for (const auto& sub : m.submissions)
    subs.push_back({{"array_job", sub.array_job}, {"merge_job", sub.merge_job}, {"shards", sub.shards}});
  return {{"format", kManifestFormat},
          {"version", kManifestVersion},
          {"sweep", {{"hash", m.sweep.hash}, {"runs", m.sweep.runs}, {"shards", m.sweep.shards}}},
          {"arguments", m.sweep.arguments},
          {"program", m.program},
          {"cwd", m.cwd},
          {"summary", m.summary},
          {"partition", m.partition},
          {"time_limit", m.time_limit},
          {"submissions", subs}};
}

SweepManifest manifest_from_json(const json& j, const std::string& file) {
  if (!j.is_object()) throw scenario::ScenarioError(file, "", "not a sweep manifest (a JSON object)");
  if (json_string_field(j, "", "format", file) != kManifestFormat)
    throw scenario::ScenarioError(file, "/format", std::string("must be \"") + kManifestFormat + "\"");
  if (json_count_field(j, "", "version", file) != kManifestVersion)
    throw scenario::ScenarioError(file, "/version", "must be " + std::to_string(kManifestVersion));
  SweepManifest m;
  const json& sweep = json_field(j, "", "sweep", &json::is_object, "an object", file);
  m.sweep.hash = json_string_field(sweep, "/sweep", "hash", file);
  m.sweep.runs = json_count_field(sweep, "/sweep", "runs", file);
  m.sweep.shards = json_count_field(sweep, "/sweep", "shards", file);
  if (m.sweep.shards == 0) throw scenario::ScenarioError(file, "/sweep/shards", "must be >= 1");
  const json& args = json_field(j, "", "arguments", &json::is_array, "an array", file);
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (!args[i].is_string())
      throw scenario::ScenarioError(file, "/arguments/" + std::to_string(i), "must be a string");
    m.sweep.arguments.push_back(args[i].get<std::string>());
  }
  m.program = json_string_field(j, "", "program", file);
  m.cwd = json_string_field(j, "", "cwd", file);
  m.summary = json_string_field(j, "", "summary", file);
  m.partition = json_string_field(j, "", "partition", file);
  m.time_limit = json_string_field(j, "", "time_limit", file);
  const json& subs = json_field(j, "", "submissions", &json::is_array, "an array", file);
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const std::string at = "/submissions/" + std::to_string(i);
    if (!subs[i].is_object()) throw scenario::ScenarioError(file, at, "must be an object");
    SweepManifest::Submission sub{json_string_field(subs[i], at, "array_job", file),
                                  json_string_field(subs[i], at, "merge_job", file), {}};
    const json& shards = json_field(subs[i], at, "shards", &json::is_array, "an array", file);
    for (std::size_t k = 0; k < shards.size(); ++k) {
      if (!shards[k].is_number_unsigned() || shards[k].get<std::size_t>() == 0 ||
          shards[k].get<std::size_t>() > m.sweep.shards)
        throw scenario::ScenarioError(file, at + "/shards/" + std::to_string(k),
                                      "must be a shard number in 1.." + std::to_string(m.sweep.shards));
      sub.shards.push_back(shards[k].get<std::size_t>());
    }
    m.submissions.push_back(sub);
  }
  return m;
}

std::string shard_script(const SweepManifest& m, const fs::path& dir) {
  const std::string n = std::to_string(m.sweep.shards);
  const std::string cmd = shell_quote(m.program) + " batch " + shell_words(m.sweep.arguments);
  return "#!/bin/sh\n"
         "# Array task K runs shard K/" + n + " of the sweep " + m.sweep.hash + " (" +
         std::to_string(m.sweep.runs) + " runs).\n"
         "# Written and submitted by merge-studio batch --slurm (docs/cluster.md).\n"
         "cd " + shell_quote(m.cwd) + " || exit 2\n"
         "k=$SLURM_ARRAY_TASK_ID\n" +
         cmd + " --shard \"$k/" + n + "\" --out " + shell_quote((dir / "parts").string()) +
         "/shard-\"$k\"-of-" + n + ".json\n"
         "status=$?\n"
         "# 1: some run failed; the part holds it and the merge reports it.\n"
         "if [ \"$status\" -eq 1 ]; then exit 0; fi\n"
         "exit \"$status\"\n";
}

std::string merge_script(const SweepManifest& m, const fs::path& dir) {
  std::vector<std::string> parts;
  for (std::size_t k = 1; k <= m.sweep.shards; ++k)
    parts.push_back(part_path(dir, k, m.sweep.shards).string());
  const std::string cmd = shell_quote(m.program) + " batch-merge " + shell_words(parts);
  return "#!/bin/sh\n"
         "# Merges the " + std::to_string(m.sweep.shards) + " parts of the sweep " + m.sweep.hash +
         " into its summary.\n"
         "# Written and submitted by merge-studio batch --slurm (docs/cluster.md).\n"
         "cd " + shell_quote(m.cwd) + " || exit 2\n" +
         cmd + " --out " + shell_quote((dir / m.summary).string()) + "\n"
         "status=$?\n"
         "# 1: some run failed; the summary is written and says which.\n"
         "if [ \"$status\" -eq 1 ]; then exit 0; fi\n"
         "exit \"$status\"\n";
}

std::optional<std::map<std::string, JobState>> job_states(const std::vector<std::string>& jobs) {
  if (jobs.empty() || !on_path("squeue")) return std::nullopt;
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  std::map<std::string, JobState> states;
  // Finished jobs: sacct where accounting is on (squeue forgets them after MinJobAge).
  if (on_path("sacct")) {
    const ProgramResult r = run_program({"sacct", "-n", "-P", "-X", "-j", list, "-o", "JobID,State"});
    std::istringstream in(r.status == 0 ? r.output : "");
    for (std::string line; std::getline(in, line);) {
      const auto bar = line.find('|');
      if (bar == std::string::npos) continue;
      const std::string state = line.substr(bar + 1);
      states[line.substr(0, bar)] = {state.substr(0, state.find(' ')), ""};
    }
  }
  // Live jobs and those finished a short while ago: squeue, which wins.
  const ProgramResult r =
      run_program({"squeue", "-h", "--states=all", "-r", "-j", list, "-o", "%i|%T|%r"});
  if (r.status != 0 && states.empty()) return std::nullopt;
  std::istringstream in(r.status == 0 ? r.output : "");
  for (std::string line; std::getline(in, line);) {
    const auto a = line.find('|'), b = line.rfind('|');
    if (a == std::string::npos || b == a) continue;
    states[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
  }
  return states;
}

const char* phase_name(ShardPhase p) {
  switch (p) {
    case ShardPhase::kDone: return "done";
    case ShardPhase::kPending: return "pending";
    case ShardPhase::kRunning: return "running";
    case ShardPhase::kFailed: return "failed";
    case ShardPhase::kNotSubmitted: return "not submitted";
    case ShardPhase::kUnknown: break;
  }
  return "unknown";
}

namespace {
// What Slurm says of the task that ran shard `s`, which wrote no part of this sweep.
void classify(ShardStatus& s, const std::optional<std::map<std::string, JobState>>& states) {
  if (!states) {
    s.phase = ShardPhase::kUnknown;
    s.detail = "no part yet; squeue cannot be asked";
    return;
  }
  const auto it = states->find(s.job);
  if (it == states->end()) {
    s.phase = ShardPhase::kFailed;
    s.detail = "Slurm no longer knows the task and it wrote no part";
    return;
  }
  const std::string& st = it->second.state;
  s.detail = st + (it->second.reason.empty() || it->second.reason == "None" ? "" : " (" + it->second.reason + ")");
  if (st == "PENDING" || st == "REQUEUED" || st == "SUSPENDED" || st == "CONFIGURING")
    s.phase = ShardPhase::kPending;
  else if (st == "RUNNING" || st == "COMPLETING")
    s.phase = ShardPhase::kRunning;
  else
    s.phase = ShardPhase::kFailed;
  if (st == "COMPLETED") s.detail = "COMPLETED without writing its part";
}
}  // namespace

std::vector<ShardStatus> shard_statuses(const SweepManifest& m, const fs::path& dir,
                                        const std::optional<std::map<std::string, JobState>>& states) {
  std::vector<ShardStatus> out;
  for (std::size_t k = 1; k <= m.sweep.shards; ++k) {
    ShardStatus s{k, ShardPhase::kNotSubmitted, "", ""};
    for (const auto& sub : m.submissions)
      if (std::find(sub.shards.begin(), sub.shards.end(), k) != sub.shards.end())
        s.job = sub.array_job + "_" + std::to_string(k);
    const fs::path part = part_path(dir, k, m.sweep.shards);
    if (fs::exists(part)) {
      try {
        const BatchPart p = load_part(part);
        if (p.sweep_hash == m.sweep.hash) {
          out.push_back({k, ShardPhase::kDone, s.job, std::to_string(p.runs.size()) + " runs"});
          continue;
        }
        s.detail = "its part is of another sweep (" + p.sweep_hash + ")";
      } catch (const scenario::ScenarioError& e) {
        s.detail = std::string("bad part: ") + e.what();
      }
      s.phase = ShardPhase::kFailed;
    } else if (!s.job.empty()) {
      classify(s, states);
    }
    out.push_back(s);
  }
  return out;
}

int submit_sweep(const SlurmRequest& q, const SweepInfo& sweep) {
  if (!on_path("sbatch")) throw std::runtime_error("sbatch not found: --slurm needs the Slurm client");
  std::optional<SweepManifest> earlier = earlier_submission(q, sweep);
  SweepManifest m = earlier.value_or(SweepManifest{});
  m.sweep = sweep;
  m.program = program_path();
  m.cwd = fs::current_path().string();
  m.summary = q.summary;
  m.partition = q.partition;
  m.time_limit = q.time_limit;
  write_directory(m, q.dir);
  const std::vector<std::size_t> shards = q.only.empty() ? all_shards(sweep.shards) : q.only;
  m.submissions.push_back(submit_jobs(m, q.dir, shards));
  scenario::write_file_atomically(manifest_path(q.dir), manifest_to_json(m).dump(2) + "\n");
  const auto& sub = m.submissions.back();
  // With --wait the summary goes to stdout, so the job ids go to stderr.
  std::ostream& os = q.wait ? std::cerr : std::cout;
  os << "array job " << sub.array_job << " (shards " << join(shards, ",") << " of "
            << sweep.shards << ", " << sweep.runs << " runs), merge job " << sub.merge_job << "\n"
            << "summary: " << (q.dir / q.summary).string() << "\n"
            << "progress: merge-studio batch-status " << shell_quote(q.dir.string()) << "\n"
            << std::flush;
  return q.wait ? wait_for_sweep(m, q.dir) : kExitOk;
}

int print_sweep_status(const fs::path& dir) {
  const fs::path file = manifest_path(dir);
  const SweepManifest m = manifest_from_json(read_json_file(file), file.string());
  const auto states = job_states(manifest_jobs(m));
  const auto statuses = shard_statuses(m, dir, states);
  std::cout << "sweep " << m.sweep.hash << ": " << m.sweep.runs << " runs in " << m.sweep.shards
            << " shards\n";
  for (const auto& s : statuses) {
    std::cout << "  shard " << s.shard << "/" << m.sweep.shards << "  " << phase_name(s.phase)
              << (s.job.empty() ? "" : "  job " + s.job) << (s.detail.empty() ? "" : "  " + s.detail)
              << "\n";
  }
  std::cout << "shards: " << phase_counts(statuses) << "\n";
  if (!m.submissions.empty() && states) {
    const auto it = states->find(m.submissions.back().merge_job);
    std::cout << "merge job " << m.submissions.back().merge_job << ": "
              << (it == states->end() ? std::string("no longer known to Slurm")
                                      : it->second.state + (it->second.reason == "None" ? "" : " (" + it->second.reason + ")"))
              << "\n";
  }
  const fs::path summary = dir / m.summary;
  std::cout << "summary: " << summary.string() << (fs::exists(summary) ? "" : " (not yet written)") << "\n";
  if (failed_shards(statuses).empty()) return kExitOk;
  std::cout << "re-submit the failed shards alone with:\n  " << resubmit_command(m, dir, failed_shards(statuses)) << "\n";
  return kExitFailed;
}

}  // namespace merge::cli
