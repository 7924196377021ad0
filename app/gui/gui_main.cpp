// The GUI's entry point: parses its arguments and starts the window or the offscreen driver.
#include <iostream>

#include "gui.hpp"
#include "termination.hpp"

namespace merge::gui {

int run_gui(const std::vector<std::string>& args) {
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
  install_termination_handlers();
  return o.offscreen ? run_offscreen(o) : run_window(o);
}

}  // namespace merge::gui
