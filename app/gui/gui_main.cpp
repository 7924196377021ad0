// merge::cli::run_gui (merge-studio with no command) and the `gui` command.
#include <iostream>

#include "cli/command.hpp"
#include "gui.hpp"

namespace merge::gui {
namespace {
int run_gui_args(const std::vector<std::string>& args) {
  GuiOptions o;
  std::string err;
  bool help = false;
  if (!parse_gui_args(args, &o, &err, &help)) {
    std::cerr << "merge-studio gui: " << err << "\n" << kGuiHelp;
    return 2;
  }
  if (help) {
    std::cout << kGuiHelp;
    return 0;
  }
  return o.offscreen ? run_offscreen(o) : run_window(o);
}

int gui_command(const std::vector<std::string>& args) { return run_gui_args(args); }

const merge::cli::Registration kGuiCommand{
    {"gui", "Interactive editor and planner (window, or --offscreen --script FILE)", kGuiHelp,
     gui_command}};
}  // namespace
}  // namespace merge::gui

namespace merge::cli {
int run_gui(int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return merge::gui::run_gui_args(args);
}
}  // namespace merge::cli
