// merge-studio batch-merge PARTS... --out summary.csv|summary.json: the parts of a sharded batch
// (batch --shard K/N) combined into the summary of the unsharded batch.
#include <iostream>

#include "cli/batch_shards.hpp"
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/summary.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio batch-merge PART... [--out summary.csv|summary.json]\n"
    "\n"
    "Combines the parts that `merge-studio batch ... --shard K/N --out PART` wrote into the\n"
    "summary of the whole sweep: the rows of the unsharded batch, in its order, as CSV on\n"
    "stdout or --out FILE (.csv or .json, written atomically). Refuses, naming the file, the\n"
    "field and the reason, a part of another sweep, a run given twice and runs no part holds.\n"
    "\n"
    "Exit status: 0 every run completed, 1 some run failed (the summary is still written),\n"
    "2 bad input (nothing written).\n";

int run_batch_merge(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {"out"});
  if (p.positional.empty()) throw UsageError("batch-merge wants the PART files");
  const std::string out = p.get("out").value_or("");
  const bool json_out = summary_out_is_json(out);
  std::vector<std::filesystem::path> files(p.positional.begin(), p.positional.end());
  const std::vector<PartRun> runs = merge_part_files(files);
  for (const auto& r : runs)
    if (!r.error.empty()) std::cerr << r.row.file << ": planner refused a request: " << r.error << "\n";
  std::cerr << tally_line(runs);
  const auto rows = summary_rows(runs);
  write_output(out, json_out ? json_table(rows) : csv_table(rows));
  return any_failed(runs) ? kExitFailed : kExitOk;
}

const Registration reg{{"batch-merge", "The parts of a sharded batch combined into its summary",
                        kHelp, run_batch_merge}};

}  // namespace
}  // namespace merge::cli
