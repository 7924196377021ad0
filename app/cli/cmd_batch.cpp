// merge-studio batch DIR|FILES... [--set key=v1,v2 ...]: many scenarios and parameter sweeps,
// whole, one shard of them (--shard K/N), or all shards on a Slurm cluster (--slurm).
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli/batch_shards.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/planner_summary.hpp"
#include "cli/slurm_jobs.hpp"
#include "cli/summary.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/run_io.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_config.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio batch DIR|FILE... [--set key=v1[,v2...] ...] [--planner LIST]\n"
    "                                      [--out summary.csv|summary.json] [--summary FILE.md]\n"
    "       merge-studio batch ... --shard K/N --out part.json\n"
    "       merge-studio batch ... --slurm --dir SHARED_DIR [--tasks N] [--partition P]\n"
    "                              [--time-limit T] [--wait] [--only-shards LIST]\n"
    "\n"
    "Closed-loop runs of many scenarios (a DIR means every *.json in it, sorted) over the\n"
    "cartesian product of the --set sweeps, with a progress bar on stderr and a summary of\n"
    "every run's metrics: CSV on stdout, or --out FILE (.csv or .json, written atomically).\n"
    "\n"
    "  --set key=values  a sweep axis: key is a dotted path or a JSON pointer into the scenario\n"
    "                    (planner.lattice.gamma, vehicles.1.v_mps, /sim/duration_s), values are\n"
    "                    JSON, comma-separated; e.g. --set planner.lattice.gamma=0.9,0.95,0.99\n"
    "  --planner LIST    comma-separated from: safe or dmdp (default: the DMDP planner as the file\n"
    "                    sets it), bounded, paper, idm, sumo (SUMO's own driver; with\n"
    "                    traffic.engine=sumo); both = dmdp,idm\n"
    "  --out FILE        summary file (.csv or .json)\n"
    "  --summary FILE    also a Markdown table per planner and sweep value, the seeds\n"
    "                    (traffic.seed) pooled: merged, collisions, lane-end stops, min TTC,\n"
    "                    merge time, RMS jerk (\"-\": stdout; not with --shard or --slurm)\n"
    "\n"
    "Sweeps beyond one machine (docs/cluster.md):\n"
    "  --shard K/N       only the K-th of N disjoint, balanced slices of the runs (dealt in\n"
    "                    rounds of N in the order above, round r starting at shard r mod N + 1);\n"
    "                    --out is then a part (JSON) for merge-studio batch-merge, which gives\n"
    "                    the summary of the unsharded batch\n"
    "  --slurm           submit the sweep to Slurm and exit: an array job of --tasks shards and\n"
    "                    a merge job that runs after all of them succeeded; prints the job ids\n"
    "  --dir DIR         (with --slurm, required) a directory every node sees: job scripts,\n"
    "                    parts, logs and the summary (--out names it, default summary.csv)\n"
    "  --tasks N         shards, one array task each (default: the runs, at most 32)\n"
    "  --partition P     the Slurm partition (default: the cluster's)\n"
    "  --time-limit T    each task's Slurm time limit (minutes, or [D-]HH:MM:SS)\n"
    "  --wait            wait for the jobs, then print the summary (or the failed shards)\n"
    "  --only-shards L   re-submit only these shards of the sweep in DIR (e.g. 2,5-7)\n"
    "                    `merge-studio batch-status DIR` shows the shards' progress.\n"
    "\n"
    "Every combination is validated before anything runs. Exit status: 0 every run completed,\n"
    "1 some run failed (lane-end violation or planner refusal; the summary is still written),\n"
    "2 bad input.\n";

const std::vector<std::string> kValued = {"set",   "planner",   "out",        "summary",    "shard",
                                          "dir",   "tasks",     "partition",  "time-limit", "only-shards"};
const std::vector<std::string> kFlags = {"slurm", "wait"};
// Options that shape the submission, not the sweep: the job scripts leave them out.
const std::vector<std::string> kSubmissionOptions = {"out",        "shard", "dir",  "tasks",
                                                     "partition", "slurm", "wait", "time-limit",
                                                     "only-shards"};

void progress(std::size_t done, std::size_t total, const std::string& what) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/"
            << total << " " << what << "\033[K" << std::flush;
}

struct BatchRun {
  std::string file, overrides;
  scenario::Scenario s;
  study::PlannerConfig planner;
};

// The scenario files of the positional arguments: files as given, a DIR's *.json sorted.
std::vector<std::filesystem::path> input_files(const std::vector<std::string>& positional) {
  std::vector<std::filesystem::path> files;
  for (const auto& a : positional) {
    const std::filesystem::path path(a);
    if (!std::filesystem::is_directory(path)) {
      files.push_back(path);
      continue;
    }
    std::vector<std::filesystem::path> in_dir;
    for (const auto& e : std::filesystem::directory_iterator(path))
      if (e.is_regular_file() && e.path().extension() == ".json") in_dir.push_back(e.path());
    std::sort(in_dir.begin(), in_dir.end());
    if (in_dir.empty()) throw UsageError("no *.json scenario in " + a);
    files.insert(files.end(), in_dir.begin(), in_dir.end());
  }
  return files;
}

// Every run of the sweep, in its stable order: file, then combination, then planner.
std::vector<BatchRun> expand_runs(const ParsedArgs& p) {
  std::string list = p.get("planner").value_or("dmdp");
  if (list == "both") list = "dmdp,idm";
  const std::vector<study::PlannerConfig> planners = planner_list(list);
  const auto combos = sweep(p.all("set"));
  std::vector<BatchRun> runs;
  for (const auto& f : input_files(p.positional))
    for (const auto& c : combos) {
      scenario::Scenario s = load_with_overrides(f, c);
      std::string text;
      for (const auto& o : c) text += (text.empty() ? "" : " ") + o.text;
      for (study::PlannerConfig k : planners) {
        // "dmdp" runs the DMDP planner as the file sets it (its model and prediction).
        if (k.label() == "dmdp") {
          k.model = s.planner.model;
          k.prediction = s.planner.prediction;
        }
        runs.push_back({f.string(), text, s, k});
      }
    }
  return runs;
}

std::string sweep_hash_of(const std::vector<BatchRun>& runs) {
  std::vector<RunIdentity> ids;
  ids.reserve(runs.size());
  for (const auto& r : runs)
    ids.push_back({run_key(r.file, r.overrides, r.planner.label()),
                   scenario::scenario_to_json(study::configured(r.s, r.planner)).dump()});
  return sweep_hash(ids);
}

PartRun execute(const BatchRun& job, std::size_t index, std::vector<SummaryRow>* rows) {
  const sim::Run run = study::run_planner(job.s, job.planner);
  if (run.end == sim::EndReason::kPlannerError)
    std::cerr << "\n" << job.file << ": planner refused a request: " << run.error << "\n";
  if (run.end == sim::EndReason::kWorldError)
    std::cerr << "\n" << job.file << " [" << job.overrides << "]: " << run.error << "\n";
  const SummaryRow row{job.file, job.s.name, job.planner.label(), job.overrides,
                       sim::compute_metrics(run, study::configured(job.s, job.planner))};
  rows->push_back(row);
  return {index, run_key(job.file, job.overrides, row.planner), to_json_row(row), run.failed(),
          run.end == sim::EndReason::kPlannerError ? run.error : ""};
}

std::vector<PartRun> execute_all(const std::vector<BatchRun>& runs,
                                 const std::vector<std::size_t>& indices,
                                 std::vector<SummaryRow>* rows) {
  std::vector<PartRun> done;
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const BatchRun& job = runs[indices[i]];
    progress(i, indices.size(), job.s.name + " " + job.planner.label());
    done.push_back(execute(job, indices[i], rows));
  }
  progress(indices.size(), indices.size(), "done");
  std::cerr << "\n";
  return done;
}

// The command line of one shard: the sweep's arguments without the submission's options.
std::vector<std::string> sweep_arguments(const ParsedArgs& p) {
  std::vector<std::string> args = p.positional;
  for (const auto& [name, value] : p.options)
    if (std::find(kSubmissionOptions.begin(), kSubmissionOptions.end(), name) ==
        kSubmissionOptions.end())
      args.push_back("--" + name + "=" + value);
  return args;
}

SlurmRequest slurm_request(const ParsedArgs& p, std::size_t runs) {
  SlurmRequest q;
  if (!p.get("dir")) throw UsageError("--slurm wants --dir SHARED_DIR (a directory every node sees)");
  q.dir = std::filesystem::absolute(*p.get("dir")).lexically_normal();
  q.partition = p.get("partition").value_or("");
  q.time_limit = p.get("time-limit").value_or("");
  if (!q.time_limit.empty() && !valid_time_limit(q.time_limit))
    throw UsageError("--time-limit wants minutes or [D-]HH:MM:SS, got '" + q.time_limit + "'");
  q.shards = std::min<std::size_t>(std::max<std::size_t>(runs, 1), 32);
  if (const auto t = p.get("tasks")) q.shards = parse_shard_count(*t);
  if (q.shards > runs)
    throw UsageError("--tasks " + std::to_string(q.shards) + " is more than the sweep's " +
                     std::to_string(runs) + " runs");
  if (const auto only = p.get("only-shards")) q.only = parse_shard_list(*only, q.shards);
  q.wait = p.get("wait").has_value();
  const std::string out = p.get("out").value_or("summary.csv");
  if (std::filesystem::path(out).has_parent_path())
    throw UsageError("with --slurm, --out is a file name in --dir, got " + out);
  summary_out_is_json(out);
  q.summary = out;
  return q;
}

int run_batch(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, kValued, kFlags);
  if (p.positional.empty()) throw UsageError("batch wants a DIR or scenario FILEs");
  const std::string out = p.get("out").value_or("");
  const bool json_out = summary_out_is_json(out);
  if (p.get("slurm") && p.get("shard")) throw UsageError("--slurm and --shard exclude each other");
  if (p.get("summary") && (p.get("slurm") || p.get("shard")))
    throw UsageError("--summary goes with a local batch, not with --shard or --slurm");
  for (const char* o : {"dir", "tasks", "partition", "time-limit", "wait", "only-shards"})
    if (!p.get("slurm") && p.get(o)) throw UsageError(std::string("--") + o + " goes with --slurm");
  const std::vector<BatchRun> runs = expand_runs(p);
  if (p.get("slurm")) {
    const SlurmRequest q = slurm_request(p, runs.size());
    return submit_sweep(q, {sweep_hash_of(runs), runs.size(), q.shards, sweep_arguments(p)});
  }
  std::vector<std::size_t> indices(runs.size());
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = i;
  std::optional<ShardSpec> shard;
  if (const auto s = p.get("shard")) {
    if (!out.empty() && !json_out) throw UsageError("with --shard, --out is a part (.json): " + out);
    shard = parse_shard(*s);
    indices = shard_runs(runs.size(), *shard);
  }
  std::vector<SummaryRow> rows;
  const std::vector<PartRun> done = execute_all(runs, indices, &rows);
  std::cerr << tally_line(done);
  if (shard) {
    const BatchPart part{sweep_hash_of(runs), runs.size(), *shard, done};
    write_output(out, part_to_json(part).dump() + "\n");
  } else {
    write_output(out, json_out ? json_table(summary_rows(done)) : csv_table(summary_rows(done)));
    if (const auto summary = p.get("summary"))
      write_output(*summary, planner_summary_markdown(rows, "traffic.seed"));
  }
  return any_failed(done) ? kExitFailed : kExitOk;
}

const Registration reg{{"batch", "Many scenarios and parameter sweeps, a CSV/JSON summary",
                        kHelp, run_batch}};

}  // namespace
}  // namespace merge::cli
