// Tests of the GUI: the edit API and the worker (no GL), atomic saves, and the real UI driven by
// scripts offscreen (OSMesa), as a separate process (autosave after SIGKILL), and in a real GLFW
// window under Xvfb. DISPLAY is not needed (the Xvfb test sets its own).
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "app_state.hpp"
#include "gui.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "render/image.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;

namespace {

using merge_test::kBinary;
using merge_test::kSource;
using merge_test::light_scenario;
using merge_test::read_text;
using merge_test::run_script;
using merge_test::temp_dir;
using merge_test::write_light;
using merge_test::write_text;

bool wait_until(const std::function<bool()>& f, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return f();
}

/// fork + exec with extra environment variables; DISPLAY is removed unless given.
pid_t spawn(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    unsetenv("DISPLAY");
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, double timeout_s) {
  int status = 0;
  if (!wait_until([&] { return waitpid(pid, &status, WNOHANG) == pid; }, timeout_s)) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
}

/// The offscreen editor (800x600) as a process of its own, running `script` with the state
/// folder `state`; `autosave_now`: an autosave after every edit.
pid_t spawn_offscreen(const std::string& script, const std::string& state, bool autosave_now) {
  std::vector<std::string> args{kBinary, "gui", "--offscreen", "--size", "800x600",
                                "--script", script, "--state-dir", state};
  if (autosave_now) args.insert(args.end(), {"--autosave-interval", "0"});
  return spawn(args);
}

/// The autosave that the editor process `pid` wrote in the state folder `state`
/// (autosave-<pid>-<start time>.json), "" while there is none.
std::string autosave_of_process(const std::string& state, pid_t pid) {
  const std::string prefix = "autosave-" + std::to_string(pid) + "-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(state, ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0 && e.path().extension() == ".json")
      return e.path().string();
  return "";
}

/// Waits until the editor process `pid` has written an autosave; returns it ("" on timeout).
std::string wait_for_autosave(const std::string& state, pid_t pid) {
  std::string found;
  wait_until([&] { return !(found = autosave_of_process(state, pid)).empty(); }, 60);
  return found;
}

/// Sends SIGTERM to the editor process `pid` once it has written `marker` (a screenshot its
/// script takes), and returns its exit status as wait_exit does (-3: no marker in time).
int terminate_once_written(pid_t pid, const std::string& marker) {
  const bool written = wait_until([&] { return fs::exists(marker); }, 120);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the PNG complete
  kill(pid, SIGTERM);
  const int rc = wait_exit(pid, 60);
  return written ? rc : -3;
}

/// Kills a process as a crash would, and reaps it.
void crash(pid_t pid) {
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

}  // namespace

TEST(GuiEdit, UndoRedoAndDirtyCoverEveryEdit) {
  gui::AppState app;
  gui::set_document(app, light_scenario(), "x.json", false);
  EXPECT_FALSE(app.doc.dirty);
  gui::apply_edit(app, [](scenario::Scenario& s) { s.ego.v_mps = 17.5; });
  gui::apply_edit(app, [](scenario::Scenario& s) { s.vehicles.pop_back(); });
  EXPECT_TRUE(app.doc.dirty);
  EXPECT_EQ(app.doc.undo.size(), 2u);
  // A widget gesture over several frames is one undo step.
  for (int f = 0; f < 5; ++f) {
    gui::begin_frame(app);
    app.draft.ego.l_m = f + 1.0;
    gui::commit_edits(app, /*gesture_active=*/f < 4);
  }
  EXPECT_EQ(app.doc.undo.size(), 3u);
  EXPECT_DOUBLE_EQ(app.doc.scenario.ego.l_m, 5.0);
  EXPECT_TRUE(gui::undo(app));
  EXPECT_DOUBLE_EQ(app.doc.scenario.ego.l_m, 0.0);
  EXPECT_TRUE(gui::undo(app));
  EXPECT_EQ(app.doc.scenario.vehicles.size(), 3u);
  EXPECT_TRUE(gui::undo(app));
  EXPECT_FALSE(app.doc.dirty);  // back to the saved state
  EXPECT_FALSE(gui::undo(app));
  EXPECT_TRUE(gui::redo(app));
  EXPECT_DOUBLE_EQ(app.doc.scenario.ego.v_mps, 17.5);
  // An invalid edit is kept (the user is typing) but reported and not planned.
  gui::apply_edit(app, [](scenario::Scenario& s) { s.road.lane_end_m = 10; });
  EXPECT_FALSE(app.validation_error.empty());
}

TEST(GuiEdit, UndoAndRedoBothDropADragInProgress) {
  gui::AppState app;
  gui::set_document(app, light_scenario(), "x.json", false);
  gui::apply_edit(app, [](scenario::Scenario& s) { s.ego.v_mps = 17.5; });
  // A speed-limit point is being dragged (its gesture is open) when undo is pressed.
  app.drag_point = 0;
  app.gesture_open = true;
  EXPECT_TRUE(gui::undo(app));
  EXPECT_EQ(app.drag_point, -1);
  EXPECT_FALSE(app.gesture_open);
  // The same for redo: the dragged point must not keep editing the redone document.
  app.drag_point = 0;
  app.gesture_open = true;
  EXPECT_TRUE(gui::redo(app));
  EXPECT_DOUBLE_EQ(app.doc.scenario.ego.v_mps, 17.5);
  EXPECT_EQ(app.drag_point, -1);
  EXPECT_FALSE(app.gesture_open);
  EXPECT_EQ(app.status, "Redo");
}

TEST(GuiWorker, NewestGenerationWinsAndStaleResultsAreDropped) {
  gui::AppState app;
  gui::set_document(app, light_scenario(), "", false);
  for (int i = 0; i < 4; ++i)
    gui::apply_edit(app, [&](scenario::Scenario& s) { s.ego.v_mps = 18.0 + i; });
  ASSERT_TRUE(wait_until([&] { gui::poll_worker(app); return gui::plan_idle(app); }, 120));
  ASSERT_TRUE(app.result.has_value());
  EXPECT_EQ(app.result->generation, app.generation);
  EXPECT_TRUE(app.result->ok) << app.result->error;
  EXPECT_DOUBLE_EQ(app.result->scenario.ego.v_mps, 21.0);
  EXPECT_EQ(app.results_accepted, 1);
  EXPECT_TRUE(app.result->has_estimate);
  EXPECT_GT(app.result->estimate.states, 0);
  // Above the memory budget: refused with a message, not frozen.
  gui::apply_edit(app, [](scenario::Scenario& s) {
    s.planner.lattice.memory_budget_bytes = 1 << 16;
  });
  ASSERT_TRUE(wait_until([&] { gui::poll_worker(app); return gui::plan_idle(app); }, 60));
  EXPECT_FALSE(app.result->ok);
  EXPECT_NE(app.result->error.find("Refused"), std::string::npos) << app.result->error;
}

TEST(GuiFiles, KilledWriterLeavesTheOldFileIntact) {
  const std::string dir = temp_dir("atomic");
  const std::string path = dir + "/scenario.json";
  std::string err;
  ASSERT_TRUE(gui::write_atomic(path, "old contents\n", &err)) << err;
  const std::string marker = dir + "/started";
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string huge(std::size_t{256} << 20, 'x');
    gui::write_atomic(path, huge, nullptr, [&](std::size_t) {
      if (!fs::exists(marker)) std::ofstream(marker) << "1";
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    });
    _exit(0);
  }
  ASSERT_TRUE(wait_until([&] { return fs::exists(marker); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read_text(path), "old contents\n");
  ASSERT_TRUE(gui::write_atomic(path, "new contents\n", &err)) << err;
  EXPECT_EQ(read_text(path), "new contents\n");
  fs::remove_all(dir);
}

TEST(GuiOffscreen, ScriptedEditingUndoSaveAndScreenshot) {
  const std::string dir = temp_dir("script");
  const std::string scn = write_light(dir);
  const std::string out = dir + "/saved.json", shot = dir + "/shot.png";
  const std::string script = dir + "/test.script";
  write_text(script,
             "open " + scn + "\n"
             "wait_idle 120\n"
             "assert_state plan_ok == true\n"
             "assert_count /vehicles 3\n"
             "click_item \"Add vehicle\"\n"
             "assert_count /vehicles 4\n"
             "assert_state dirty == true\n"
             "assert_model /vehicles/3/id == v4\n"
             "click_item \"tab:Speed limit\"\n"
             "wait 2\n"
             "# drag the only point from 100 km/h down to 60 km/h (data coordinates: m, km/h)\n"
             "drag_data speed_limit 0 100.008 0 60 8\n"
             "assert_model /speed_limit/0/v_mps < 17.0\n"
             "assert_model /speed_limit/0/v_mps > 16.3\n"
             "assert_state undo == 2\n"
             "key ctrl+z\n"
             "assert_model /speed_limit/0/v_mps == 27.78 1e-9\n"
             "key ctrl+y\n"
             "assert_model /speed_limit/0/v_mps < 17.0\n"
             "key ctrl+z\n"
             "dblclick_data speed_limit 300 50\n"
             "assert_count /speed_limit 2\n"
             "assert_model /speed_limit/1/l_m ~ 300 2\n"
             "key ctrl+z\n"
             "assert_count /speed_limit 1\n"
             "wait_idle 120\n"
             "assert_state stale_dropped >= 0\n"
             "save " + out + "\n"
             "assert_state dirty == false\n"
             "assert_file " + out + " /vehicles/3/id == v4\n"
             "click_item \"tab:Scenario\"\n"
             "screenshot " + shot + "\n");
  scenario::Scenario final_model;
  const int rc = run_script(script, dir + "/state",
                            [&](gui::AppState& app) { final_model = app.doc.scenario; });
  ASSERT_EQ(rc, 0);
  const scenario::Scenario saved = scenario::load_scenario(out);
  EXPECT_EQ(saved.vehicles.size(), 4u);
  ASSERT_EQ(saved.speed_limit.points.size(), 1u);
  EXPECT_DOUBLE_EQ(saved.speed_limit.points[0].v_mps, 27.78);
  EXPECT_TRUE(saved == final_model);
  render::Image img;
  std::string err;
  ASSERT_TRUE(render::read_png(shot, &img, &err)) << err;
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 760);
  // The bird's-eye view's grass and the DMDP ego's blue are on screen.
  int grass = 0, blue = 0;
  for (int y = 0; y < img.height; y += 2)
    for (int x = 0; x < img.width; x += 2) {
      const auto c = img.at(x, y);
      if (render::colour_distance(c, {196, 214, 178, 255}) < 6) ++grass;
      if (render::colour_distance(c, {0, 114, 178, 255}) < 10) ++blue;
    }
  EXPECT_GT(grass, 5000);
  EXPECT_GT(blue, 50);
  fs::remove_all(dir);
}

TEST(GuiOffscreen, BadFileIsAnErrorAndQuitAsksAboutUnsavedChanges) {
  const std::string dir = temp_dir("bad");
  write_text(dir + "/bad.json", "{ \"version\": 1, \"road\": ");
  write_text(dir + "/wrong.json", "{ \"version\": 1, \"ego\": {\"v_mps\": -3} }");
  const std::string script = dir + "/test.script";
  write_text(script,
             "open " + dir + "/bad.json\n"
             "wait 3\n"
             "assert_state modal == Error\n"
             "assert_state error contains bad.json\n"
             "click_item OK\n"
             "wait 2\n"
             "assert_state modal == \"\"\n"
             "open " + dir + "/wrong.json\n"
             "wait 3\n"
             "assert_state modal == Error\n"
             "click_item OK\n"
             "set /ego/v_mps 19.5\n"
             "assert_state dirty == true\n"
             "quit\n"
             "wait 3\n"
             "assert_state modal == \"Unsaved changes\"\n"
             "click_item \"Cancel##quit\"\n"
             "wait 2\n"
             "assert_state modal == \"\"\n"
             "quit\n"
             "wait 3\n"
             "click_item \"Quit without saving\"\n"
             "wait 5\n"
             "echo not reached\n"
             "assert_state dirty == false\n");
  // The last assertion would fail: quitting must end the script first.
  EXPECT_EQ(run_script(script, dir + "/state"), 0);
  fs::remove_all(dir);
}

TEST(GuiOffscreen, AutosaveIsOfferedAfterACrash) {
  const std::string dir = temp_dir("crash");
  const std::string scn = write_light(dir);
  const std::string state = dir + "/state";
  write_text(dir + "/edit.script",
             "open " + scn + "\nset /ego/v_mps 21\nwait 5\nsleep 600\n");
  const pid_t pid = spawn_offscreen(dir + "/edit.script", state, true);
  ASSERT_GT(pid, 0);
  const std::string autosave = wait_for_autosave(state, pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  crash(pid);
  ASSERT_FALSE(autosave.empty());
  write_text(dir + "/recover.script",
             "wait 3\n"
             "assert_state modal == \"Recover unsaved work?\"\n"
             "assert_state autosave_of contains light.json\n"  // the prompt names the file
             "click_item Recover\n"
             "wait 2\n"
             "assert_model /ego/v_mps == 21\n"
             "assert_state dirty == true\n"
             "assert_state path contains light.json\n"
             "quit force\n");
  const pid_t p2 = spawn_offscreen(dir + "/recover.script", state, false);
  EXPECT_EQ(wait_exit(p2, 120), 0);
  EXPECT_FALSE(fs::exists(autosave));  // recovered: the crashed editor's autosave is gone
  EXPECT_EQ(autosave_of_process(state, p2), "");  // and a clean exit removes the recoverer's
  fs::remove_all(dir);
}

// An autosave belongs to the editor that wrote it: a second editor started on the same state
// folder while the first still runs offers nothing and leaves the first's autosave alone. Once
// the first has crashed, its autosave is offered, by one editor at a time: one started while
// another offers it does not.
TEST(GuiOffscreen, TheAutosaveOfARunningEditorIsNotOffered) {
  const std::string dir = temp_dir("two");
  const std::string scn = write_light(dir);
  const std::string state = dir + "/state";
  write_text(dir + "/edit.script", "open " + scn + "\nset /ego/v_mps 21\nwait 5\nsleep 600\n");
  const pid_t first = spawn_offscreen(dir + "/edit.script", state, true);
  ASSERT_GT(first, 0);
  const std::string autosave = wait_for_autosave(state, first);
  write_text(dir + "/none.script", "wait 3\nassert_state modal == \"\"\nquit force\n");
  const int second_rc = wait_exit(spawn_offscreen(dir + "/none.script", state, false), 120);
  const bool kept = !autosave.empty() && fs::exists(autosave);
  crash(first);
  ASSERT_FALSE(autosave.empty());
  EXPECT_EQ(second_rc, 0);  // no recovery prompt while the first runs
  EXPECT_TRUE(kept);
  write_text(dir + "/offer.script",
             "wait 3\nassert_state modal == \"Recover unsaved work?\"\n"
             "assert_state autosave_of contains light.json\nsleep 600\n");
  const pid_t third = spawn_offscreen(dir + "/offer.script", state, false);
  // the third editor offers it once its prompt is up (its script then sleeps)
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const int fourth_rc = wait_exit(spawn_offscreen(dir + "/none.script", state, false), 120);
  crash(third);
  EXPECT_EQ(fourth_rc, 0);  // not offered twice at once
  EXPECT_TRUE(fs::exists(autosave));
  fs::remove_all(dir);
}

// An edit undone back to the file leaves nothing to recover: its autosave is removed, and a
// crash after that offers none.
TEST(GuiOffscreen, AnEditUndoneRemovesItsAutosave) {
  const std::string dir = temp_dir("undone");
  const std::string scn = write_light(dir);
  const std::string state = dir + "/state";
  write_text(dir + "/edit.script",
             "open " + scn + "\nset /ego/v_mps 21\nwait 5\nsleep 3\nundo\nwait 5\nsleep 600\n");
  const pid_t pid = spawn_offscreen(dir + "/edit.script", state, true);
  ASSERT_GT(pid, 0);
  const std::string autosave = wait_for_autosave(state, pid);
  const bool removed = !autosave.empty() && wait_until([&] { return !fs::exists(autosave); }, 60);
  crash(pid);
  ASSERT_FALSE(autosave.empty());
  ASSERT_TRUE(removed);
  write_text(dir + "/after.script", "wait 3\nassert_state modal == \"\"\nquit force\n");
  const pid_t p2 = spawn_offscreen(dir + "/after.script", state, false);
  EXPECT_EQ(wait_exit(p2, 120), 0);
  fs::remove_all(dir);
}

// SIGTERM (a logout, `kill`) ends the editor at its next frame. With unsaved changes it
// autosaves them then, the last edit included though the periodic autosave has not caught up,
// and leaves them for the next editor to offer; with none it exits cleanly, leaving no files.
TEST(GuiOffscreen, SigtermKeepsTheUnsavedWorkForRecovery) {
  const std::string dir = temp_dir("sigterm");
  const std::string scn = write_light(dir);
  const std::string state = dir + "/state";
  // The first edit is autosaved at once, the second not for 1000 s.
  write_text(dir + "/edit.script", "open " + scn + "\nset /ego/v_mps 21\nwait 5\nset /ego/v_mps 22\n"
             "wait 5\nscreenshot " + dir + "/edited.png\nsleep 600\n");
  const pid_t pid = spawn({kBinary, "gui", "--offscreen", "--size", "800x600", "--script",
                           dir + "/edit.script", "--state-dir", state, "--autosave-interval", "1000"});
  ASSERT_GT(pid, 0);
  EXPECT_EQ(terminate_once_written(pid, dir + "/edited.png"), 128 + SIGTERM);
  write_text(dir + "/recover.script",
             "wait 3\n"
             "assert_state modal == \"Recover unsaved work?\"\n"
             "click_item Recover\n"
             "wait 2\n"
             "assert_model /ego/v_mps == 22\n"
             "assert_state dirty == true\n"
             "quit force\n");
  EXPECT_EQ(wait_exit(spawn_offscreen(dir + "/recover.script", state, false), 120), 0);

  // Nothing unsaved: a clean exit.
  write_text(dir + "/clean.script", "open " + scn + "\nwait 5\nscreenshot " + dir + "/clean.png\nsleep 600\n");
  const pid_t p2 = spawn_offscreen(dir + "/clean.script", state, true);
  ASSERT_GT(p2, 0);
  EXPECT_EQ(terminate_once_written(p2, dir + "/clean.png"), 128 + SIGTERM);
  const std::string prefix = "autosave-" + std::to_string(p2) + "-";
  for (const auto& e : fs::directory_iterator(state))
    EXPECT_NE(e.path().filename().string().rfind(prefix, 0), 0u) << e.path();  // no file left
  fs::remove_all(dir);
}

TEST(GuiOffscreen, ExportsPresentationFrames) {
  const std::string dir = temp_dir("export");
  const std::string scn = write_light(dir);
  write_text(dir + "/export.script",
             "open " + scn + "\nwait_idle 120\nseek 4.35\nwait 2\nexport " + dir + "/frames 5 4\n"
             "wait_export 120\nassert_state export_frames == 4\n"
             "assert_state t ~ 4.35 1e-9\n");  // the playback time it had before
  ASSERT_EQ(run_script(dir + "/export.script", dir + "/state"), 0);
  for (int i = 0; i < 4; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", i);
    EXPECT_TRUE(fs::exists(dir + "/frames" + name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir + "/frames/frame_00004.png"));
  if (std::system("command -v ffmpeg >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(dir + "/frames/playback.mp4"));
  }
  fs::remove_all(dir);
}

// An Xvfb display of its own for the window tests, stopped at the end of the test. Xvfb picks
// a free display number itself (-displayfd) and writes it once it accepts connections: two
// tests run at once (ctest -j2) never race for the same number.
struct XvfbDisplay {
  static constexpr const char* kXvfb = "/usr/bin/Xvfb";
  pid_t pid = -1;
  std::string name;  // ":99"
  bool up = false;

  XvfbDisplay() {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid = spawn({kXvfb, "-displayfd", std::to_string(fds[1]), "-screen", "0", "1600x900x24",
                 "-nolisten", "tcp"});
    close(fds[1]);
    std::string number;  // "99\n"
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (pid > 0 && std::chrono::steady_clock::now() < end) {
      pollfd p{fds[0], POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char c = 0;
      if (read(fds[0], &c, 1) != 1 || c == '\n') break;  // Xvfb exited, or the whole number
      number += c;
    }
    close(fds[0]);
    up = !number.empty();
    name = ":" + number;
  }
  ~XvfbDisplay() {
    if (pid <= 0) return;
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
  std::string env() const { return "DISPLAY=" + name; }
};

TEST(GuiWindow, OpensAGlfwWindowUnderXvfb) {
  if (!fs::exists(XvfbDisplay::kXvfb)) GTEST_SKIP() << "Xvfb is not installed (/usr/bin/Xvfb): skipping the window test";
  const std::string dir = temp_dir("window");
  const std::string scn = write_light(dir);
  int rc = -3;
  bool up = false;
  {
    XvfbDisplay x;
    up = x.up;
    if (up) {
      write_text(dir + "/win.script", "wait_idle 120\nwait 5\nscreenshot " + dir +
                                          "/window.png\nquit force\n");
      const pid_t p = spawn({kBinary, "gui", "--script", dir + "/win.script", "--state-dir",
                             dir + "/state", "--size", "1200x700", scn},
                            {x.env()});
      rc = wait_exit(p, 150);
    }
  }
  ASSERT_TRUE(up) << "Xvfb did not start";
  ASSERT_EQ(rc, 0);
  render::Image img;
  std::string err;
  ASSERT_TRUE(render::read_png(dir + "/window.png", &img, &err)) << err;
  EXPECT_EQ(img.width, 1200);
  EXPECT_EQ(img.height, 700);
  int grass = 0;
  for (int y = 0; y < img.height; y += 2)
    for (int xx = 0; xx < img.width; xx += 2)
      if (render::colour_distance(img.at(xx, y), {196, 214, 178, 255}) < 6) ++grass;
  EXPECT_GT(grass, 2000);
  fs::remove_all(dir);
}

// Real keys through X and GLFW: three Ctrl+Z taps sent at once (each pressed and released
// within microseconds, as xdotool does and a busy machine's frames see them) are three undos.
// ImGui 1.86 reads a key once a frame; without the window's input queue taps were lost.
TEST(GuiWindow, QuickKeyTapsAreNotLost) {
  const char* xdotool = "/usr/bin/xdotool";
  if (!fs::exists(XvfbDisplay::kXvfb) || !fs::exists(xdotool))
    GTEST_SKIP() << "Xvfb or xdotool is not installed: skipping the real-input test";
  const std::string dir = temp_dir("keys");
  const std::string scn = write_light(dir);
  // Three edits, then the keyboard is left to X for 5 s; the assertions follow.
  write_text(dir + "/keys.script",
             "wait_idle 120\nset /ego/v_mps 21\nwait 3\nset /ego/v_mps 22\nwait 3\n"
             "set /ego/v_mps 23\nwait 3\nscreenshot " + dir + "/ready.png\nreal_input 5\n"
             "assert_state undo == 0\nassert_state redo == 3\nassert_model /ego/v_mps == 20\n"
             "quit force\n");
  int rc = -3, sent = -3;
  bool up = false;
  {
    XvfbDisplay x;
    up = x.up;
    if (up) {
      const pid_t p = spawn({kBinary, "gui", "--script", dir + "/keys.script", "--state-dir",
                             dir + "/state", "--size", "1200x700", scn},
                            {x.env()});
      if (wait_until([&] { return fs::exists(dir + "/ready.png"); }, 150))
        sent = wait_exit(spawn({xdotool, "search", "--sync", "--name", "Merge Studio", "windowfocus",
                                "--sync", "key", "ctrl+z", "ctrl+z", "ctrl+z"},
                               {x.env()}),
                         30);
      rc = wait_exit(p, 150);
    }
  }
  ASSERT_TRUE(up) << "Xvfb did not start";
  EXPECT_EQ(sent, 0) << "xdotool failed";
  EXPECT_EQ(rc, 0) << "the script's assertions after the taps failed";
  fs::remove_all(dir);
}
