// The offscreen platform: the real UI in an OSMesa context, driven by a script. No GLFW here.
#include <GL/osmesa.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "app_state.hpp"
#include "gui.hpp"
#include "keys.hpp"
#include "redraw.hpp"
#include "render/gl_loader.hpp"
#include "script.hpp"
#include "termination.hpp"

namespace merge::gui {

namespace {
render::GlProc osmesa_proc(const char* name) {
  return reinterpret_cast<render::GlProc>(OSMesaGetProcAddress(name));
}

}  // namespace

void set_key_map(ImGuiIO& io) {
  io.KeyMap[ImGuiKey_Tab] = keys::kTab;
  io.KeyMap[ImGuiKey_LeftArrow] = keys::kLeft;
  io.KeyMap[ImGuiKey_RightArrow] = keys::kRight;
  io.KeyMap[ImGuiKey_UpArrow] = keys::kUp;
  io.KeyMap[ImGuiKey_DownArrow] = keys::kDown;
  io.KeyMap[ImGuiKey_PageUp] = keys::kPageUp;
  io.KeyMap[ImGuiKey_PageDown] = keys::kPageDown;
  io.KeyMap[ImGuiKey_Home] = keys::kHome;
  io.KeyMap[ImGuiKey_End] = keys::kEnd;
  io.KeyMap[ImGuiKey_Insert] = keys::kInsert;
  io.KeyMap[ImGuiKey_Delete] = keys::kDelete;
  io.KeyMap[ImGuiKey_Backspace] = keys::kBackspace;
  io.KeyMap[ImGuiKey_Space] = keys::kSpace;
  io.KeyMap[ImGuiKey_Enter] = keys::kEnter;
  io.KeyMap[ImGuiKey_Escape] = keys::kEscape;
  io.KeyMap[ImGuiKey_KeyPadEnter] = keys::kKeypadEnter;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
}

namespace {

// The script to run: the --script file, or (without one) wait for the plans, optionally take
// the --screenshot, and leave. Returns the exit code so far (2: the script cannot be read).
int prepare_script(ScriptRunner& script, const GuiOptions& o, AppState& app) {
  if (!o.script.empty()) return load_script_option(script, o.script, app);
  std::string text = "wait_idle 300\nwait 2\n";
  if (!o.screenshot.empty()) text += "screenshot \"" + o.screenshot + "\"\n";
  script.load_text(text, "<offscreen>");
  return 0;
}

// While the script waits, frames start at most every kWaitFramePeriod, as a display's would: a
// frame that took longer starts the next at once (a fixed sleep would add to every slow frame),
// and so does a worker's result (FrameWake), as it ends the window's wait for events.
constexpr auto kWaitFramePeriod = std::chrono::milliseconds(15);

// One frame at 30 frames/s of simulated time; returns false when the script has finished. The
// frame is rasterised only when the redraw gate asks for it (the buffer keeps the last one).
bool run_frame(AppState& app, ScriptRunner& script, int W, int H,
               const std::function<void(AppState&)>& on_frame,
               std::chrono::steady_clock::time_point* last_start) {
  RedrawGate& gate = app.redraw;
  ImGuiIO& io = ImGui::GetIO();
  rebuild_fonts_if_needed(app);
  io.DisplaySize = ImVec2(static_cast<float>(W), static_cast<float>(H));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = 1.0f / 30.0f;
  app.frame_dt = io.DeltaTime;
  script.before_frame(app, io);
  if (script.finished()) return false;
  if (script.waiting()) app.frame_wake->wait_until(*last_start + kWaitFramePeriod);
  *last_start = std::chrono::steady_clock::now();
  app.frame_wake->clear();
  FrameCause cause;
  cause.input = input_changed(gate, io);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  draw_ui(app);
  ImGui::Render();
  cause.new_content = content_changed(gate, app);
  cause.must_draw = script.wants_capture() || frame_is_captured(app);
  if (should_draw(gate, *ImGui::GetDrawData(), cause, steady_now_s())) {
    render::gl_viewport(0, 0, W, H);
    const ImVec4 bg = frame_clear_colour();
    render::gl_clear_color(bg.x, bg.y, bg.z, bg.w);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    // The frame ends when its pixels exist, as at a display's buffer swap: llvmpipe rasterises
    // on threads of its own, so without this a frame's cost would fall on the next frames.
    render::gl_finish();
  }
  after_render(app);
  script.after_frame(app);
  if (on_frame) on_frame(app);
  return !script.finished();
}

// The application in the current context until the script ends; returns the exit code.
int run_app(const GuiOptions& o, render::PlotAssets assets,
            const std::function<void(AppState&)>& on_exit,
            const std::function<void(AppState&)>& on_frame) {
  const int W = o.width, H = o.height;
  AppState app;
  app.offscreen = true;
  app.assets = std::move(assets);
  init_app(app, o);
  load_fonts(app);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  app.capture = [W, H] { return render::gl_read_image(W, H); };
  ScriptRunner script;
  int rc = prepare_script(script, o, app);
  auto last_start = std::chrono::steady_clock::now();
  while (!app.quit_now && termination_signal() == 0 &&
         run_frame(app, script, W, H, on_frame, &last_start)) {
  }
  if (script.failed()) rc = 1;
  if (app.ffmpeg.joinable()) app.ffmpeg.join();
  if (const int sig = termination_signal(); sig != 0) {
    exit_keeping_work(app);
    rc = 128 + sig;
  } else if (rc != 2) {
    clean_exit(app);
  }
  if (on_exit) on_exit(app);
  ImGui_ImplOpenGL3_Shutdown();
  return rc;
}

}  // namespace

int run_offscreen(const GuiOptions& o, const std::function<void(AppState&)>& on_exit,
                  const std::function<void(AppState&)>& on_frame) {
  const int W = o.width, H = o.height;
  render::PlotAssets assets;
  std::string error;
  if (!render::load_plot_assets({}, &assets, &error)) {
    std::cerr << "merge-studio: " << error << "\n";
    return 1;
  }
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    std::cerr << "merge-studio: cannot create an OSMesa GL 3.3 context\n";
    return 2;
  }
  std::vector<unsigned char> buffer(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 4);
  if (OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H) == 0 ||
      !render::load_gl(&osmesa_proc)) {
    std::cerr << "merge-studio: cannot make the OSMesa context current / load GL\n";
    OSMesaDestroyContext(ctx);
    return 2;
  }
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGuiContext* imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(W), static_cast<float>(H));
  set_key_map(io);
  const int rc = run_app(o, std::move(assets), on_exit, on_frame);
  ImGui::DestroyContext(imgui);
  if (previous != nullptr) ImGui::SetCurrentContext(previous);
  OSMesaDestroyContext(ctx);
  return rc;
}

}  // namespace merge::gui
