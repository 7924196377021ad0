#pragma once
// The command registry of merge-studio. Each cli/cmd_*.cpp defines one command and registers it
// with a static `Registration` object (the cli files are compiled into the executable, so static
// registration is safe); main.cpp looks the command up by name. The cli never knows the GUI (app/gui): main.cpp dispatches
// to either. Adding a command = adding a file:
//
//   static int run_hello(const std::vector<std::string>& args) { ...; return kExitOk; }
//   static const merge::cli::Registration reg{{"hello", "Say hello", "usage: ...", run_hello}};
#include <string>
#include <vector>

namespace merge::cli {

inline constexpr int kExitOk = 0;        // success
inline constexpr int kExitFailed = 1;    // the run failed (see each command's help)
inline constexpr int kExitBadInput = 2;  // bad command line or bad scenario file

using RunFn = int (*)(const std::vector<std::string>& args);  // args after the command name

struct Command {
  const char* name;     // "plan"
  const char* summary;  // one line for `merge-studio --help`
  const char* help;     // full text for `merge-studio plan --help`
  RunFn run;
};

/// Every registered command (in registration order; list_commands() sorts by name).
std::vector<Command>& registry();
std::vector<Command> list_commands();
const Command* find_command(const std::string& name);

struct Registration {
  explicit Registration(const Command& c) { registry().push_back(c); }
};

}  // namespace merge::cli
