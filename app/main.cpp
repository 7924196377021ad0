// merge-studio: dispatches to a command of the cli (cli/cmd_*.cpp) or to the GUI (gui/gui.hpp),
// two peers that never include each other.
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/common.hpp"
#include "gui/gui.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace {

int run_gui(int argc, char** argv, int first_arg) {
  return merge::gui::run_gui(std::vector<std::string>(argv + first_arg, argv + argc));
}

// The `gui` command lists the GUI in `merge-studio --help` beside the cli's commands.
int gui_command(const std::vector<std::string>& args) { return merge::gui::run_gui(args); }
const merge::cli::Registration kGuiCommand{
    {"gui", "Interactive editor and planner (window, or --offscreen --script FILE)",
     merge::gui::kGuiHelp, gui_command}};

void usage(std::ostream& os) {
  os << "usage: merge-studio [COMMAND [ARGS...]]\n"
        "       merge-studio [GUI OPTIONS] [FILE.json]   (the GUI; see merge-studio gui --help)\n"
        "       merge-studio --version\n"
        "  With no command, starts the GUI.\n\ncommands:\n";
  for (const auto& c : merge::cli::list_commands()) {
    std::string n = c.name;
    n.resize(std::max<std::size_t>(n.size(), 12), ' ');
    os << "  " << n << "  " << c.summary << "\n";
  }
  os << "\n`merge-studio COMMAND --help` shows a command's options.\n"
        "Exit status: 0 success, 1 failed run, 2 bad input.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace merge::cli;
  if (argc < 2) return run_gui(argc, argv, 1);
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return kExitOk;
  }
  if (name == "--version") {
    std::cout << "merge-studio " << MERGE_STUDIO_VERSION << "\n";  // the CMake project version
    return kExitOk;
  }
  // GUI options (`merge-studio --offscreen --script F`) and a scenario to open
  // (`merge-studio scenarios/x.json`) start the GUI, which parses them.
  const bool json_file = name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
  if ((name.rfind("--", 0) == 0 || json_file) && !find_command(name)) return run_gui(argc, argv, 1);
  const Command* cmd = find_command(name);
  if (!cmd) {
    std::cerr << "merge-studio: unknown command '" << name << "'\n";
    usage(std::cerr);
    return kExitBadInput;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << cmd->help;
      return kExitOk;
    }
  try {
    // `bench --gui` drives the real UI offscreen: the GUI implements it (gui/gui_bench.cpp).
    if (name == "bench" && std::find(args.begin(), args.end(), "--gui") != args.end())
      return merge::gui::run_gui_bench(args);
    return cmd->run(args);
  } catch (const UsageError& e) {
    std::cerr << "merge-studio " << name << ": " << e.what() << "\n(see merge-studio " << name
              << " --help)\n";
    return kExitBadInput;
  } catch (const merge::scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "merge-studio " << name << ": " << e.what() << "\n";
    return kExitFailed;
  }
}
