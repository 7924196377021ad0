// Command line of the GUI and the start-up shared by both platforms.
#include <cstdlib>
#include <stdexcept>

#include "app_state.hpp"
#include "gui.hpp"

namespace merge::gui {

const char* const kGuiHelp =
    "usage: merge-studio [gui] [OPTIONS] [SCENARIO.json]\n"
    "  Starts the interactive editor and planner (a GLFW window).\n"
    "options:\n"
    "  --offscreen            run the same UI in an OSMesa context (no display, no GLFW)\n"
    "  --script FILE          feed scripted input (docs/gui.md); exits at its end (status 1 if\n"
    "                         a command or assertion failed)\n"
    "  --screenshot FILE.png  offscreen without a script: screenshot once the plans are ready\n"
    "  --size WxH             window / offscreen size (default 1600x900)\n"
    "  --scale S              UI scale (fonts and widgets), default 1\n"
    "  --presentation         start in presentation mode\n"
    "  --state-dir DIR        autosave and recent files (default $MERGE_STUDIO_STATE_DIR or\n"
    "                         ~/.local/state/merge-studio)\n"
    "  --autosave-interval S  seconds between autosaves of unsaved changes (default 10)\n";

bool parse_gui_args(const std::vector<std::string>& args, GuiOptions* o, std::string* error,
                    bool* help) {
  *help = false;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::runtime_error(a + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") *help = true;
      else if (a == "--offscreen") o->offscreen = true;
      else if (a == "--script") o->script = value();
      else if (a == "--screenshot") o->screenshot = value();
      else if (a == "--presentation") o->presentation = true;
      else if (a == "--state-dir") o->state_dir = value();
      else if (a == "--autosave-interval") o->autosave_interval_s = std::stod(value());
      else if (a == "--scale") o->ui_scale = std::stof(value());
      else if (a == "--size") {
        const std::string v = value();
        const auto x = v.find('x');
        if (x == std::string::npos) throw std::runtime_error("--size wants WxH, got " + v);
        o->width = std::stoi(v.substr(0, x));
        o->height = std::stoi(v.substr(x + 1));
        if (o->width < 320 || o->height < 240 || o->width > 8192 || o->height > 8192)
          throw std::runtime_error("--size must be within 320x240 .. 8192x8192");
      } else if (!a.empty() && a[0] == '-') {
        throw std::runtime_error("unknown option " + a);
      } else if (o->scenario.empty()) {
        o->scenario = a;
      } else {
        throw std::runtime_error("more than one scenario file: " + a);
      }
    }
    if (o->ui_scale < 0 || o->ui_scale > 4) throw std::runtime_error("--scale must be in (0, 4]");
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

void init_app(AppState& app, const GuiOptions& o) {
  app.state_dir = o.state_dir.empty() ? default_state_dir() : o.state_dir;
  double iv = o.autosave_interval_s;
  if (iv < 0) {
    const char* e = std::getenv("MERGE_STUDIO_AUTOSAVE_S");
    iv = e != nullptr ? std::atof(e) : 10.0;
  }
  app.autosave_interval_s = iv;
  if (o.ui_scale > 0) app.ui_scale = o.ui_scale;
  app.presentation = o.presentation;
  app.want_fullscreen = o.presentation;
  app.redraw.every_frame = o.draw_every_frame;
  app.worker->set_plan_ahead(o.plan_ahead);
  set_document(app, default_scenario(), "", false);
  load_state(app);  // may ask to recover an autosave
  if (!o.scenario.empty()) open_file(app, o.scenario);
}

}  // namespace merge::gui
