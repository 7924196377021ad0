#pragma once
// A sharded batch on a Slurm cluster: the sweep's directory (manifest, job scripts, parts, logs,
// summary), the submission with sbatch (an array job of shards, then a merge job after them),
// and the shards' progress from the parts on disk and squeue/sacct (docs/cluster.md).
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace merge::cli {

/// What `batch --slurm` was asked for.
struct SlurmRequest {
  std::filesystem::path dir;          // absolute; every node must see it
  std::string partition, time_limit;  // empty: the cluster's defaults
  std::size_t shards = 1;
  std::vector<std::size_t> only;  // shards to (re-)submit; empty: all
  bool wait = false;
  std::string summary = "summary.csv";  // a file name in dir
};

/// The sweep: its identity, its size and the batch arguments that expand it.
struct SweepInfo {
  std::string hash;
  std::size_t runs = 0, shards = 1;
  std::vector<std::string> arguments;
};

/// DIR/sweep.json: the sweep, how to run a shard and every submission's job ids.
struct SweepManifest {
  SweepInfo sweep;
  std::string program, cwd, summary, partition, time_limit;
  struct Submission {
    std::string array_job, merge_job;
    std::vector<std::size_t> shards;
  };
  std::vector<Submission> submissions;
};
/// A Slurm time limit: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS or UNLIMITED.
bool valid_time_limit(const std::string& t);

nlohmann::json manifest_to_json(const SweepManifest& m);
SweepManifest manifest_from_json(const nlohmann::json& j, const std::string& file);
std::filesystem::path manifest_path(const std::filesystem::path& dir);
/// DIR/parts/shard-K-of-N.json
std::filesystem::path part_path(const std::filesystem::path& dir, std::size_t shard,
                                std::size_t shards);

/// A word for sh: unchanged when safe, else in single quotes.
std::string shell_quote(const std::string& word);
/// The array job's script (task K runs shard K) and the merge job's script.
std::string shard_script(const SweepManifest& m, const std::filesystem::path& dir);
std::string merge_script(const SweepManifest& m, const std::filesystem::path& dir);

/// A Slurm job's state ("RUNNING", "CANCELLED", ...) and squeue's reason.
struct JobState {
  std::string state, reason;
};
/// The states of the jobs (array jobs expand to "ID_TASK" entries), from squeue and, where
/// accounting is on, sacct; nullopt when neither can be asked.
std::optional<std::map<std::string, JobState>> job_states(const std::vector<std::string>& jobs);

enum class ShardPhase { kDone, kPending, kRunning, kFailed, kNotSubmitted, kUnknown };
const char* phase_name(ShardPhase p);
struct ShardStatus {
  std::size_t shard = 0;
  ShardPhase phase = ShardPhase::kUnknown;
  std::string job, detail;
};
/// Every shard's status: done when its part is on disk (and of this sweep), else what Slurm
/// says of the last task that ran it. `states`: job_states of the manifest's jobs.
std::vector<ShardStatus> shard_statuses(const SweepManifest& m, const std::filesystem::path& dir,
                                        const std::optional<std::map<std::string, JobState>>& states);

/// Writes the scripts and the manifest into q.dir, submits with sbatch, prints the job ids;
/// with q.wait waits and prints the summary. Returns the exit status.
int submit_sweep(const SlurmRequest& q, const SweepInfo& sweep);
/// `batch-status DIR`: prints every shard's status; 1 when some shard failed.
int print_sweep_status(const std::filesystem::path& dir);

}  // namespace merge::cli
