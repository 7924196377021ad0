#pragma once
// Child processes of the SUMO layer (netconvert, the SUMO worker): started with posix_spawn (safe
// in a process with threads, such as the GUI), stdout and stderr into a log file, optionally one
// end of a socket pair as the child's file descriptor 3. Waiting has a deadline.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace merge::sumo::detail {

struct SpawnSpec {
  std::vector<std::string> argv;      // argv[0] is looked up on PATH when it has no '/'
  std::vector<std::string> set_env;   // "NAME=value" added to (or replacing in) the environment
  std::filesystem::path log_file;     // stdout and stderr (created or truncated)
  int channel_fd = -1;                // becomes fd 3 of the child when >= 0
};

/// Starts the child. Throws std::runtime_error with the reason (program not found, ...).
pid_t spawn(const SpawnSpec& spec);

/// How a child ended.
struct ExitStatus {
  bool exited = false;  // normal exit with `code`
  int code = 0;
  int signal = 0;       // killed by this signal when !exited
  std::string describe() const;  // "exited with status 1", "killed by signal 9 (Killed)"
};

/// Waits up to timeout_s for the child to end; nothing when it is still running then.
std::optional<ExitStatus> wait_for_exit(pid_t pid, double timeout_s);

/// SIGKILL and reap (no zombie is left behind).
ExitStatus kill_and_reap(pid_t pid);

/// The last `max_bytes` of a text file ("" when it cannot be read), whole lines.
std::string file_tail(const std::filesystem::path& path, std::size_t max_bytes = 2000);

}  // namespace merge::sumo::detail
