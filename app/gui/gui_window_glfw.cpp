// The windowed platform: GLFW + the ImGui GLFW backend + our OpenGL3 backend build, with every GL
// function loaded through glfwGetProcAddress (the app never links libGL).
#include <GLFW/glfw3.h>
#include <dlfcn.h>
#include <imgui.h>
#include <link.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app_state.hpp"
#include "gui.hpp"
#include "render/gl_loader.hpp"
#include "redraw.hpp"
#include "script.hpp"
#include "termination.hpp"

namespace merge::gui {

namespace {
render::GlProc glfw_proc(const char* name) {
  return reinterpret_cast<render::GlProc>(glfwGetProcAddress(name));
}
void glfw_error(int code, const char* text) {
  std::cerr << "GLFW error " << code << ": " << text << "\n";
}
// Under AddressSanitizer only: the libraries loaded so far (GLFW's libGL, the Mesa driver) stay
// loaded until exit. glfwTerminate unloads them, and what the driver still holds in its globals
// then looks leaked to LeakSanitizer, from a library it can no longer name.
#if defined(__SANITIZE_ADDRESS__)  // GCC
#define MERGE_ADDRESS_SANITIZER 1
#elif defined(__has_feature)        // clang
#if __has_feature(address_sanitizer)
#define MERGE_ADDRESS_SANITIZER 1
#endif
#endif
void keep_libraries_loaded_for_leak_reports() {
#if defined(MERGE_ADDRESS_SANITIZER)
  std::vector<std::string> loaded;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0')
          static_cast<std::vector<std::string>*>(out)->emplace_back(info->dlpi_name);
        return 0;
      },
      &loaded);
  for (const std::string& name : loaded) dlopen(name.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
}
// The window icon, assets/icon.png. A window without it still works: a bad file only warns.
void set_window_icon(GLFWwindow* window, const std::filesystem::path& png) {
  render::Image icon;
  std::string error;
  if (!render::read_png(png.string(), &icon, &error)) {
    std::cerr << "merge-studio: window icon: " << error << "\n";
    return;
  }
  GLFWimage image{icon.width, icon.height, icon.rgba.data()};
  glfwSetWindowIcon(window, 1, &image);
}
std::string title_of(const AppState& app) {
  const std::string name = app.doc.path.empty()
                               ? std::string("untitled")
                               : std::filesystem::path(app.doc.path).filename().string();
  return name + (app.doc.dirty ? " *" : "") + " - Merge Studio";
}

// A GL 3.3 core window with its context current and the GL functions loaded; nullptr (after
// saying why, GLFW terminated) when that fails.
GLFWwindow* open_window(const GuiOptions& o, const std::filesystem::path& icon) {
  glfwSetErrorCallback(glfw_error);
  if (glfwInit() == GLFW_FALSE) {
    std::cerr << "merge-studio: cannot open a window (no display?). Use --offscreen.\n";
    return nullptr;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "Merge Studio", nullptr, nullptr);
  if (window == nullptr) {
    std::cerr << "merge-studio: cannot create a GL 3.3 window\n";
    glfwTerminate();
    return nullptr;
  }
  set_window_icon(window, icon);
  glfwMakeContextCurrent(window);
  keep_libraries_loaded_for_leak_reports();
  glfwSwapInterval(1);
  if (!render::load_gl(&glfw_proc)) {
    std::cerr << "merge-studio: cannot load the OpenGL 3 functions\n";
    glfwDestroyWindow(window);
    glfwTerminate();
    return nullptr;
  }
  return window;
}

// Full screen on and off (presentation mode), restoring the window's place and size.
struct FullscreenToggle {
  bool on = false;
  int saved_x = 0, saved_y = 0, saved_w = 0, saved_h = 0;

  void follow(GLFWwindow* window, bool want) {
    if (want == on) return;
    on = want;
    GLFWmonitor* mon = glfwGetPrimaryMonitor();
    const GLFWvidmode* mode = mon != nullptr ? glfwGetVideoMode(mon) : nullptr;
    if (on && mode != nullptr) {
      glfwGetWindowPos(window, &saved_x, &saved_y);
      glfwGetWindowSize(window, &saved_w, &saved_h);
      glfwSetWindowMonitor(window, mon, 0, 0, mode->width, mode->height, mode->refreshRate);
    } else if (!on) {
      glfwSetWindowMonitor(window, nullptr, saved_x, saved_y, saved_w, saved_h, 0);
    }
  }
};

// Keys and typed characters, handed to ImGui at most one change of a key a frame. ImGui 1.86
// reads a key as held or not once a frame, so a key pressed and released between two frames (a
// quick tap, two taps within a frame while the machine is busy) would be lost, and characters
// typed right after a shortcut would be applied before it (Ctrl+A, then typing, inserted the text
// into the old one). Events are queued in the order they came; each frame applies them in that
// order up to the first release after a press (the keys pressed together are seen together:
// Ctrl+Z whose Ctrl is released first) or the first that would change a key twice.
struct InputEvent {
  bool is_char = false;
  int key = 0, scancode = 0, action = 0, mods = 0;
  unsigned int c = 0;
};
std::vector<InputEvent> g_input_queue;

void queue_key(GLFWwindow*, int key, int scancode, int action, int mods) {
  g_input_queue.push_back({false, key, scancode, action, mods, 0});
}
void queue_char(GLFWwindow*, unsigned int c) { g_input_queue.push_back({true, 0, 0, 0, 0, c}); }

// Applies this frame's share of the queue.
void apply_queued_input(GLFWwindow* window) {
  std::vector<int> changed;  // keys pressed or released in this frame
  bool pressed = false;      // a key was pressed in this frame
  std::size_t i = 0;
  for (; i < g_input_queue.size(); ++i) {
    const InputEvent& e = g_input_queue[i];
    if (e.is_char) {
      ImGui_ImplGlfw_CharCallback(window, e.c);
      continue;
    }
    if (e.action != GLFW_REPEAT) {
      if (e.action == GLFW_RELEASE && pressed) break;
      if (std::find(changed.begin(), changed.end(), e.key) != changed.end()) break;
      changed.push_back(e.key);
      pressed = pressed || e.action == GLFW_PRESS;
    }
    ImGui_ImplGlfw_KeyCallback(window, e.key, e.scancode, e.action, e.mods);
  }
  g_input_queue.erase(g_input_queue.begin(), g_input_queue.begin() + static_cast<std::ptrdiff_t>(i));
}

// Set when the window system asks for the window's contents again (exposed, resized).
bool g_window_damaged = true;
void on_window_refresh(GLFWwindow*) { g_window_damaged = true; }

// Waits for events when nothing moves (no plan running, no playback, export, script, dialog or
// queued input), and for a display frame's time after a frame that was not drawn, polls
// otherwise (a worker's result is an event: FrameWake); then hands this frame's input to ImGui.
// The close button asks first when there are unsaved changes.
void handle_events(GLFWwindow* window, AppState& app, const ScriptRunner& script, bool last_drawn) {
  const bool idle = plan_idle(app) && !app.play.playing && !app.exp.active && !script.active() &&
                    app.modal == Modal::kNone && g_input_queue.empty();
  if (idle) glfwWaitEventsTimeout(0.25);
  else if (!last_drawn) glfwWaitEventsTimeout(1.0 / 60.0);
  else glfwPollEvents();
  apply_queued_input(window);
  if (glfwWindowShouldClose(window) != 0) {
    glfwSetWindowShouldClose(window, GLFW_FALSE);
    app.quit_requested = true;
  }
}

// One frame: the script's input, the UI, GL drawing and the buffer swap when the redraw gate
// asks for them, the script's checks. Returns false when the script has finished (the frame is
// still shown); *drawn tells whether this frame was drawn.
bool run_frame(GLFWwindow* window, AppState& app, ScriptRunner& script, int* fw, int* fh,
               bool* drawn) {
  RedrawGate& gate = app.redraw;
  ImGuiIO& io = ImGui::GetIO();
  rebuild_fonts_if_needed(app);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  app.frame_dt = io.DeltaTime;
  if (script.active()) {
    script.before_frame(app, io);
    if (script.finished()) return false;
  }
  FrameCause cause;
  cause.input = input_changed(gate, io);
  ImGui::NewFrame();
  draw_ui(app);
  ImGui::Render();
  glfwGetFramebufferSize(window, fw, fh);
  cause.new_content = content_changed(gate, app);
  cause.must_draw = g_window_damaged || script.wants_capture() || frame_is_captured(app);
  *drawn = should_draw(gate, *ImGui::GetDrawData(), cause, steady_now_s());
  if (*drawn) {
    g_window_damaged = false;
    render::gl_viewport(0, 0, *fw, *fh);
    const ImVec4 bg = frame_clear_colour();
    render::gl_clear_color(bg.x, bg.y, bg.z, bg.w);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  after_render(app);
  bool go_on = true;
  if (script.active()) {
    script.after_frame(app);
    go_on = !script.finished();
  }
  if (*drawn) glfwSwapBuffers(window);
  return go_on;
}

// The application in an open window, until it quits; returns the exit code.
int run_app(GLFWwindow* window, const GuiOptions& o, render::PlotAssets assets) {
  AppState app;
  app.assets = std::move(assets);
  GuiOptions opt = o;
  if (opt.ui_scale <= 0) {
    float sx = 1, sy = 1;
    glfwGetWindowContentScale(window, &sx, &sy);
    opt.ui_scale = std::clamp(sx, 1.0f, 3.0f);
  }
  init_app(app, opt);
  load_fonts(app);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  glfwSetKeyCallback(window, queue_key);  // instead of the backend's: handed on a frame at a time
  glfwSetCharCallback(window, queue_char);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  int fw = 0, fh = 0;
  app.capture = [&fw, &fh] { return render::gl_read_image(fw, fh); };
  glfwSetWindowRefreshCallback(window, on_window_refresh);
  // A worker's result ends handle_events' wait: it is drawn in the frame that follows it.
  app.frame_wake->set_hook([] { glfwPostEmptyEvent(); });
  ScriptRunner script;
  bool drawn = true;
  int rc = load_script_option(script, o.script, app);
  std::string title;
  FullscreenToggle fullscreen{false, 0, 0, o.width, o.height};
  while (!app.quit_now && termination_signal() == 0) {
    handle_events(window, app, script, drawn);
    fullscreen.follow(window, app.want_fullscreen);
    if (!run_frame(window, app, script, &fw, &fh, &drawn)) break;
    const std::string t = title_of(app);
    if (t != title) {
      title = t;
      glfwSetWindowTitle(window, title.c_str());
    }
  }
  app.frame_wake->set_hook({});  // the workers outlive the loop; GLFW ends after run_app
  if (script.failed()) rc = 1;
  if (app.ffmpeg.joinable()) app.ffmpeg.join();
  if (const int sig = termination_signal(); sig != 0) {
    exit_keeping_work(app);
    rc = 128 + sig;
  } else {
    clean_exit(app);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  return rc;
}

}  // namespace

int run_window(const GuiOptions& o) {
  render::PlotAssets assets;
  std::string error;
  if (!render::load_plot_assets({}, &assets, &error)) {
    std::cerr << "merge-studio: " << error << "\n";
    return 1;
  }
  GLFWwindow* window = open_window(o, assets.dir / "icon.png");
  if (window == nullptr) return 2;
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  const int rc = run_app(window, o, std::move(assets));
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}

}  // namespace merge::gui
