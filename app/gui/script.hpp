#pragma once
// The script runner: feeds scripted input to the real UI, one frame at a time, and checks the
// model, files and screenshots. Format: docs/gui.md ("Scripts").
#include <imgui.h>

#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "app_state.hpp"

namespace merge::gui {

class ScriptRunner {
 public:
  bool load(const std::string& path, std::string* error);
  void load_text(const std::string& text, const std::string& name = "<script>");
  bool active() const { return !lines_.empty(); }

  /// Before ImGui::NewFrame: runs immediate commands and writes this frame's input into io.
  void before_frame(AppState& app, ImGuiIO& io);
  /// After the frame was rendered (screenshots, waits).
  void after_frame(AppState& app);

  bool finished() const { return done_; }
  bool failed() const { return failed_; }
  const std::string& error() const { return error_; }
  /// The frame should not be rushed (waiting for the worker or the clock).
  bool waiting() const { return waiting_; }
  /// This frame is saved as a screenshot after it is drawn.
  bool wants_capture() const { return has_current_ && !current_.screenshot.empty(); }

 private:
  friend struct ScriptCommands;  // the script's commands (script.cpp)
  struct Frame {
    bool set_pos = false;
    ImVec2 pos{0, 0};
    int button = -1;          // mouse button to change
    bool down = false;
    float wheel = 0;
    std::vector<int> keys;    // pressed this frame (released the next)
    bool ctrl = false, shift = false, alt = false;
    std::string text;
    std::string screenshot;   // capture after this frame
    std::function<bool(AppState&)> until;  // repeat this frame until true
    double timeout_s = 0;
    std::string what;         // for timeouts
    bool platform_input = false;  // the platform's keyboard and mouse drive this frame
  };
  void fail(const std::string& m);
  void run_command(AppState& app, const std::vector<std::string>& t);
  ImVec2 item_point(AppState& app, const std::string& name, float fx = 0.5f, float fy = 0.5f);
  ImVec2 data_point(AppState& app, const std::string& plot, double x, double y);
  void click_at(ImVec2 p, int button, int clicks);
  void drag(ImVec2 a, ImVec2 b, int frames);

  std::vector<std::string> lines_;
  std::string name_;
  std::size_t next_ = 0;
  int line_no_ = 0;
  std::deque<Frame> frames_;
  Frame current_;
  bool has_current_ = false;
  std::vector<int> held_keys_;
  ImVec2 mouse_{-1, -1};
  bool mouse_down_[3] = {false, false, false};
  bool done_ = false, failed_ = false, waiting_ = false;
  std::string error_;
  double wait_started_ = -1;
};

/// Loads the script given on the command line (--script) into `script`; an empty path loads
/// nothing. A script that cannot be read is reported on stderr and makes the app quit. Returns
/// the exit code so far: 0, or 2 when the script cannot be read.
int load_script_option(ScriptRunner& script, const std::string& path, AppState& app);

}  // namespace merge::gui
