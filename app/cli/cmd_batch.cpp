// merge-studio batch DIR|FILES... [--set key=v1,v2 ...]: many scenarios and parameter sweeps.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/planner_summary.hpp"
#include "cli/summary.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/sim/simulator.hpp"
#include "merge/study/planner_config.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio batch DIR|FILE... [--set key=v1[,v2...] ...] [--planner LIST]\n"
    "                                      [--out summary.csv|summary.json] [--summary FILE.md]\n"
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
    "                    merge time, RMS jerk (\"-\": stdout)\n"
    "\n"
    "Every combination is validated before anything runs. Exit status: 0 every run completed,\n"
    "1 some run failed (lane-end violation or planner refusal; the summary is still written),\n"
    "2 bad input.\n";

void progress(std::size_t done, std::size_t total, const std::string& what) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '#')
            << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/"
            << total << " " << what << "\033[K" << std::flush;
}

int run_batch(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"set", "planner", "out", "summary"});
  if (p.positional.empty()) throw UsageError("batch wants a DIR or scenario FILEs");
  std::string list = p.get("planner").value_or("dmdp");
  if (list == "both") list = "dmdp,idm";
  const std::vector<study::PlannerConfig> planners = planner_list(list);
  const std::string out = p.get("out").value_or("");
  const bool json_out = out.size() >= 5 && out.compare(out.size() - 5, 5, ".json") == 0;
  if (!out.empty() && !json_out && !(out.size() >= 4 && out.compare(out.size() - 4, 4, ".csv") == 0))
    throw UsageError("--out must end in .csv or .json: " + out);

  std::vector<std::filesystem::path> files;
  for (const auto& a : p.positional) {
    const std::filesystem::path path(a);
    if (std::filesystem::is_directory(path)) {
      std::vector<std::filesystem::path> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(path))
        if (e.is_regular_file() && e.path().extension() == ".json") in_dir.push_back(e.path());
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) throw UsageError("no *.json scenario in " + a);
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.push_back(path);
    }
  }
  const auto combos = sweep(p.all("set"));

  struct Job {
    std::string file, overrides;
    scenario::Scenario s;
    study::PlannerConfig planner;
  };
  std::vector<Job> jobs;
  for (const auto& f : files)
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
        jobs.push_back({f.string(), text, s, k});
      }
    }

  std::vector<SummaryRow> rows;
  bool failed = false;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    progress(i, jobs.size(), jobs[i].s.name + " " + jobs[i].planner.label());
    const sim::Run run = study::run_planner(jobs[i].s, jobs[i].planner);
    if (run.failed()) failed = true;
    if (run.end == sim::EndReason::kPlannerError) {
      std::cerr << "\n" << jobs[i].file << ": planner refused a request: " << run.error << "\n";
    }
    if (run.end == sim::EndReason::kWorldError)
      std::cerr << "\n" << jobs[i].file << " [" << jobs[i].overrides << "]: " << run.error << "\n";
    rows.push_back({jobs[i].file, jobs[i].s.name, jobs[i].planner.label(), jobs[i].overrides,
                    sim::compute_metrics(run, study::configured(jobs[i].s, jobs[i].planner))});
  }
  progress(jobs.size(), jobs.size(), "done");
  std::cerr << "\n";
  // The safety tally (docs/safety.md): unsafe runs and why, runs that needed a fallback.
  int unsafe = 0, prohibited = 0, lane_end = 0, collisions = 0, fell_back = 0;
  for (const auto& r : rows) {
    const sim::SafetyMeasures& q = r.metrics.safety;
    unsafe += q.unsafe;
    prohibited += q.prohibited_steps_before_merge > 0;
    lane_end += r.metrics.lane_end_violation;
    collisions += q.collision;
    fell_back += r.metrics.fallbacks > 0;
  }
  std::cerr << "batch: " << rows.size() << " runs, " << unsafe << " unsafe (" << prohibited
            << " entered a prohibited zone before the merge, " << lane_end
            << " reached the lane end unmerged, " << collisions << " collided), " << fell_back
            << " used a fallback\n";
  write_output(out, json_out ? json_table(rows) : csv_table(rows));
  if (const auto summary = p.get("summary"))
    write_output(*summary, planner_summary_markdown(rows, "traffic.seed"));
  return failed ? kExitFailed : kExitOk;
}

const Registration reg{{"batch", "Many scenarios and parameter sweeps, a CSV/JSON summary",
                        kHelp, run_batch}};

}  // namespace
}  // namespace merge::cli
