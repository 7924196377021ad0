// merge-studio batch-status DIR: the shards of a sweep submitted with batch --slurm --dir DIR.
#include "cli/command.hpp"
#include "cli/common.hpp"
#include "cli/slurm_jobs.hpp"

namespace merge::cli {
namespace {

const char* kHelp =
    "usage: merge-studio batch-status DIR\n"
    "\n"
    "The progress of a sweep submitted with `merge-studio batch ... --slurm --dir DIR`: each\n"
    "shard done (its part is in DIR/parts), pending, running or failed (from squeue, and sacct\n"
    "where the cluster keeps accounting), the merge job and the summary; for failed shards,\n"
    "the command that re-submits them alone (--only-shards).\n"
    "\n"
    "Exit status: 0 no shard failed, 1 some shard failed, 2 bad input (no sweep in DIR).\n";

int run_batch_status(const std::vector<std::string>& args) {
  const ParsedArgs p = parse_args(args, {});
  if (p.positional.size() != 1) throw UsageError("batch-status wants one DIR");
  return print_sweep_status(p.positional.front());
}

const Registration reg{{"batch-status", "The shards of a sweep submitted to Slurm", kHelp,
                        run_batch_status}};

}  // namespace
}  // namespace merge::cli
