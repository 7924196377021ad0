#pragma once
// What the GUI tests share: temporary folders, small files, the light scenario and a script run
// by the real UI offscreen (OSMesa, no DISPLAY).
#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "app_state.hpp"
#include "gui.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "render/image.hpp"

namespace merge_test {

inline const std::string kSource = MERGE_SOURCE_DIR;
/// The merge-studio program of the build tree.
inline const std::string kBinary = std::string(MERGE_BINARY_DIR) + "/merge-studio";

inline std::string temp_dir(const std::string& name) {
  std::string t = "/tmp/merge_gui_" + name + "_XXXXXX";
  std::vector<char> b(t.begin(), t.end());
  b.push_back('\0');
  const char* d = mkdtemp(b.data());
  return d != nullptr ? std::string(d) : std::string("/tmp");
}

inline std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::string& p, const std::string& t) { std::ofstream(p) << t; }

/// The paper's scenario 2 with a shorter horizon and run, so that a re-plan takes ~1 s.
inline merge::scenario::Scenario light_scenario() {
  merge::scenario::Scenario s =
      merge::scenario::load_scenario(kSource + "/scenarios/paper_scenario2.json");
  s.planner.lattice.horizon_steps = 10;
  s.sim.duration_s = 20;
  return s;
}

inline std::string write_light(const std::string& dir) {
  const std::string p = dir + "/light.json";
  merge::scenario::save_scenario(light_scenario(), p);
  return p;
}

/// The options of a scripted offscreen run (1280x760, no autosave).
inline merge::gui::GuiOptions script_options(const std::string& script, const std::string& state) {
  merge::gui::GuiOptions o;
  o.offscreen = true;
  o.script = script;
  o.width = 1280;
  o.height = 760;
  o.state_dir = state;
  o.autosave_interval_s = 1000;
  return o;
}

/// Runs a script file in the offscreen UI (1280x760); on_exit sees the final state.
inline int run_script(const std::string& script, const std::string& state,
                      const std::function<void(merge::gui::AppState&)>& on_exit = {}) {
  return merge::gui::run_offscreen(script_options(script, state), on_exit);
}

/// Script lines that select the whole text of a typed field (a click, then Ctrl+A) and type
/// `text`, not yet committed.
inline std::string type_into(const std::string& item, const std::string& text) {
  return "click_item \"" + item + "\"\nkey ctrl+a\ntype " + text + "\n";
}

/// Writes `body` as a script in dir and runs it.
inline int run_script_text(const std::string& dir, const std::string& body,
                           const std::function<void(merge::gui::AppState&)>& on_exit = {}) {
  const std::string script = dir + "/test.script";
  write_text(script, body);
  return run_script(script, dir + "/state", on_exit);
}

/// The pixels of a screenshot in the red of the error outline within 4 px of an item's
/// rectangle (-1: the file cannot be read).
inline int red_pixels_around(const std::string& png, const merge::gui::AppState::Rect& r) {
  merge::render::Image img;
  std::string err;
  if (!merge::render::read_png(png, &img, &err)) return -1;
  int red = 0;
  const int x0 = std::max(0, static_cast<int>(r.min.x) - 4);
  const int x1 = std::min(img.width - 1, static_cast<int>(r.max.x) + 4);
  const int y0 = std::max(0, static_cast<int>(r.min.y) - 4);
  const int y1 = std::min(img.height - 1, static_cast<int>(r.max.y) + 4);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (merge::render::colour_distance(img.at(x, y), {210, 30, 30, 255}) < 40) ++red;
  return red;
}

}  // namespace merge_test
