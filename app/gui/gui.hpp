#pragma once
// Entry points of the GUI: options, the GLFW window and the offscreen (OSMesa) driver.
#include <functional>
#include <string>
#include <vector>

namespace merge::gui {

struct AppState;

struct GuiOptions {
  bool offscreen = false;
  std::string script;          // script file (see docs/gui.md)
  std::string scenario;        // scenario file to open at start
  std::string screenshot;      // offscreen without a script: screenshot when the plan is ready
  int width = 1600, height = 900;
  float ui_scale = 0;          // 0 = automatic (1, or the monitor's content scale)
  std::string state_dir;       // "" = $MERGE_STUDIO_STATE_DIR or ~/.local/state/merge-studio
  double autosave_interval_s = -1;  // < 0 = $MERGE_STUDIO_AUTOSAVE_S or 10 s
  bool presentation = false;
  bool draw_every_frame = false;  // rasterise every frame, even one identical to the last
  bool plan_ahead = true;  // the closed loops plan the next steps ahead on a second thread
};

/// The GUI as `merge-studio [gui] [OPTIONS] [FILE.json]` starts it (args after the program name
/// and the optional `gui`). Returns 0, 1 (script failure) or 2 (bad input).
int run_gui(const std::vector<std::string>& args);

/// Parses the GUI's arguments; returns false with *error (or sets *help) on a bad command line.
bool parse_gui_args(const std::vector<std::string>& args, GuiOptions* o, std::string* error,
                    bool* help);
extern const char* const kGuiHelp;

/// Runs the UI in an OSMesa context (no display, no GLFW). `on_exit` (tests) sees the final
/// state, `on_frame` (bench --gui) the state after every rendered frame. Returns 0, 1 (script
/// failure) or 2 (bad input / no context).
int run_offscreen(const GuiOptions& o, const std::function<void(AppState&)>& on_exit = {},
                  const std::function<void(AppState&)>& on_frame = {});

/// `merge-studio bench --gui [--scenarios DIR] [--size WxH]`: the editor's latency on the real
/// UI offscreen (gui_bench.cpp). Prints Markdown tables; returns 0, 1 (an edit never finished)
/// or 2 (bad arguments).
int run_gui_bench(const std::vector<std::string>& args);
/// Runs the UI in a GLFW window.
int run_window(const GuiOptions& o);

/// Shared start-up of both platforms: state dir, recent files, autosave offer, first document.
void init_app(AppState& app, const GuiOptions& o);

}  // namespace merge::gui
