// merge-studio bench --gui: how fast the editor answers an edit, measured on the real UI driven
// offscreen by a script (docs/gui.md, docs/performance.md).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app_state.hpp"
#include "gui.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace fs = std::filesystem;

namespace merge::gui {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::nan("");
constexpr double kFramePeriodS = 1.0 / 60.0;  // a 60 Hz display
constexpr int kDragFrames = 90;                // 1.5 s of dragging at 60 Hz

const char* kBenchHelp =
    "usage: merge-studio bench --gui [--scenarios DIR] [--size WxH]\n"
    "\n"
    "The editor's latency, on the real UI offscreen (OSMesa) at a 60 Hz frame rate: for\n"
    "paper_scenario1 and paper_scenario2 (from DIR, default ./scenarios, at their own grid) the\n"
    "edits typed vehicle speed, slider drag (1.5 s), speed-limit point drag (1.5 s) and add\n"
    "vehicle. Prints a Markdown table: first plan ms (from the frame of the edit to the frame\n"
    "that draws its first plan), full result ms (from the frame of the last change to the frame\n"
    "that accepts the complete result), updates/s while dragging; then where the time of each\n"
    "complete result went. Each scenario runs three times: with every frame drawn; with the\n"
    "redraw gate (a frame is drawn when it changed) and the closed loop's plans in turn; with\n"
    "the gate and the next steps planned ahead (the default). Exit 1 when an edit produced no\n"
    "complete result.\n";

struct Row {
  std::string scenario, edit;
  bool drag = false;
  double first_ms = kNaN, full_ms = kNaN, updates_per_s = kNaN;
  StageTimes stages;
};

struct Edit {
  std::string name;
  std::string commands;
  bool drag = false;
};

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// The four edits of a scenario, as script commands.
std::vector<Edit> edits_for(const scenario::Scenario& s) {
  const auto& pts = s.speed_limit.points;
  const auto& p = pts.size() > 1 ? pts[1] : pts.front();
  const double kmh = p.v_mps * 3.6;
  const double v_typed = s.vehicles.empty() ? 20.0 : s.vehicles.front().v_mps + 1.0;
  std::ostringstream typed, limit, slider;
  // The ego speed slider (0 .. 50 m/s), grabbed at its handle and moved 30 px to the left
  // (a value every 1.5 frames).
  slider << "drag_item \"Ego speed\" -30 0 " << kDragFrames << " " << s.ego.v_mps / 50.0 << " 0.5\n";
  typed << "click_item \"Speed/input\"\nkey ctrl+a\ntype " << v_typed << "\nkey enter\n";
  limit << "click_item \"tab:Speed limit\"\nwait 3\ndrag_data speed_limit " << p.l_m << " " << kmh
        << " " << p.l_m << " " << kmh - 5 << " " << kDragFrames << "\n";
  return {{"typed vehicle speed", typed.str(), false},
          {"slider drag", slider.str(), true},
          {"speed-limit point drag", limit.str(), true},
          {"add vehicle", "click_item \"tab:Scenario\"\nwait 3\nclick_item \"Add vehicle\"\n", false}};
}

std::string script_for(const std::vector<Edit>& edits) {
  std::string text = "wait_idle 600\nwait 5\n";
  for (const Edit& e : edits)
    text += "mark \"" + e.name + "\"\n" + e.commands + "mark\nwait_idle 600\nwait 5\n";
  return text + "quit force\n";
}

// Watches the frames: an edit starts when the script's mark names it, its first change is the
// first new generation, it ends at the first complete result of the last change.
struct Probe {
  std::vector<Row>* rows = nullptr;
  std::string scenario;
  const std::vector<Edit>* edits = nullptr;
  std::string mark;
  Row cur;
  bool active = false, released = false, changed = false;
  std::uint64_t last_gen = 0, last_shown = 0;
  int updates = 0;
  double frame_ms = 0;  // [ms] the frames' own time (drawing and rendering), summed
  int frames = 0;
  int frames_drawn = 0;  // app.redraw.frames_drawn after the last frame
  Clock::time_point frame_start = Clock::now(), t_first_change, t_last_change, t_release;

  void on_frame(AppState& app) {
    const auto now = Clock::now();
    frame_ms += ms_between(frame_start, now);
    ++frames;
    if (app.script_mark != mark) {
      if (!app.script_mark.empty()) {
        begin(app);
      } else if (active) {
        released = true;
        t_release = now;
      }
      mark = app.script_mark;
    }
    if (active) observe(app, now);
    // Pace the frames like the window on a 60 Hz display: a drawn frame's buffer swap waits for
    // the display; after a frame that drew nothing, the window waits for events as long, and a
    // worker's result is one (FrameWake).
    const auto next = frame_start + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(kFramePeriodS));
    const bool drawn = app.redraw.frames_drawn != frames_drawn;
    frames_drawn = app.redraw.frames_drawn;
    if (drawn) std::this_thread::sleep_until(next);
    else app.frame_wake->wait_until(next);
    frame_start = Clock::now();
  }

  void begin(const AppState& app) {
    cur = Row{};
    cur.scenario = scenario;
    cur.edit = app.script_mark;
    for (const Edit& e : *edits)
      if (e.name == cur.edit) cur.drag = e.drag;
    active = true;
    released = changed = false;
    last_gen = app.generation;
    last_shown = app.shown_updates;
    updates = 0;
  }

  void observe(const AppState& app, Clock::time_point now) {
    if (app.generation != last_gen) {  // changed during this frame: from its start
      if (!changed) t_first_change = frame_start;
      changed = true;
      t_last_change = frame_start;
      last_gen = app.generation;
    }
    if (changed && app.shown_updates != last_shown) {
      last_shown = app.shown_updates;
      if (!std::isfinite(cur.first_ms)) cur.first_ms = ms_between(t_first_change, now);
      if (!released) ++updates;
    }
    if (!released || !changed || !plan_idle(app) || !app.result) return;
    cur.full_ms = ms_between(t_last_change, now);
    if (cur.drag)
      cur.updates_per_s = updates / std::max(1e-3, ms_between(t_first_change, t_release) / 1000);
    cur.stages = app.result->stages;
    rows->push_back(cur);
    active = false;
  }
};

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

void print_tables(const std::vector<Row>& rows) {
  std::cout << "| scenario | edit | first plan ms | full result ms | updates/s |\n"
               "|---|---|---:|---:|---:|\n";
  for (const Row& r : rows)
    std::cout << "| " << r.scenario << " | " << r.edit << " | " << num(r.first_ms, 0) << " | "
              << num(r.full_ms, 0) << " | " << (r.drag ? num(r.updates_per_s, 1) : "-") << " |\n";
  std::cout << "\nWhere the time of each complete result went [ms] (the IDM loop runs beside the "
               "DMDP loop; planning ahead, its plans are made two at a time, so their times add up "
               "to more than the loop's):\n\n"
               "| scenario | edit | estimate | first plan | DMDP loop | its plans, both threads (n) | its partials | IDM loop "
               "| figures | value map |\n"
               "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    const StageTimes& t = r.stages;
    std::cout << "| " << r.scenario << " | " << r.edit << " | " << num(t.estimate_ms, 1) << " | "
              << num(t.first_plan_ms, 1) << " | " << num(t.dmdp_loop_ms, 0) << " | "
              << num(t.dmdp_plans_ms, 0) << " (" << t.dmdp_plans << ") | " << num(t.partials_ms, 0) << " | "
              << num(t.idm_loop_ms, 1) << " | " << num(t.figures_ms, 1) << " | "
              << num(t.value_map_ms, 0) << " |\n";
  }
}

bool parse_bench_args(const std::vector<std::string>& args, std::string* dir, int* w, int* h) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--gui") continue;
    if (i + 1 >= args.size()) return false;
    if (args[i] == "--scenarios") *dir = args[++i];
    else if (args[i] == "--size" && std::sscanf(args[++i].c_str(), "%dx%d", w, h) == 2) continue;
    else return false;
  }
  return *w > 0 && *h > 0;
}

}  // namespace

int run_gui_bench(const std::vector<std::string>& args) {
  std::string dir = "scenarios";
  GuiOptions o;
  o.offscreen = true;
  if (!parse_bench_args(args, &dir, &o.width, &o.height)) {
    std::cerr << "merge-studio bench: bad arguments\n" << kBenchHelp;
    return 2;
  }
  char state[] = "/tmp/merge_bench_gui_XXXXXX";
  if (mkdtemp(state) == nullptr) return 1;
  o.state_dir = state;
  o.autosave_interval_s = 1e9;
  std::cout << "load average before: " << load_average() << "\n\n";
  // Each scenario in three set-ups, one after the other: every frame drawn (as without the redraw
  // gate), frames drawn when they change with the closed loop's plans in turn, and the default:
  // frames drawn when they change, the next steps planned ahead.
  struct Mode {
    const char* title;
    bool every_frame, plan_ahead;
  };
  const Mode modes[] = {
      {"Every frame drawn (without the redraw gate), planning ahead:", true, true},
      {"Frames drawn only when they change, the closed loop's plans in turn (2 threads each):", false, false},
      {"Frames drawn only when they change, planning ahead (the default; docs/gui.md):", false, true}};
  constexpr int kModes = 3;
  std::vector<Row> rows[kModes];
  std::size_t expected = 0;
  std::string frame_notes[kModes];
  for (const char* name : {"paper_scenario1", "paper_scenario2"}) {
    o.scenario = (fs::path(dir) / (std::string(name) + ".json")).string();
    const std::vector<Edit> edits = edits_for(scenario::load_scenario(o.scenario));
    expected += edits.size();
    o.script = std::string(state) + "/bench.script";
    std::ofstream(o.script) << script_for(edits);
    for (int m = 0; m < kModes; ++m) {
      o.draw_every_frame = modes[m].every_frame;
      o.plan_ahead = modes[m].plan_ahead;
      Probe probe;
      probe.rows = &rows[m];
      probe.scenario = name;
      probe.edits = &edits;
      int drawn = 0;
      run_offscreen(o, {}, [&](AppState& app) {
        probe.on_frame(app);
        drawn = app.redraw.frames_drawn;
      });
      frame_notes[m] += "- " + std::string(name) + ": " + std::to_string(probe.frames) +
                            " frames built, " + std::to_string(drawn) + " drawn, " +
                            num(probe.frame_ms / std::max(1, probe.frames), 1) +
                            " ms a frame (UI built, drawn by OSMesa when it changed)\n";
    }
  }
  bool all_rows = true;
  for (int m = 0; m < kModes; ++m) {
    std::cout << "## " << modes[m].title << "\n\n";
    print_tables(rows[m]);
    std::cout << "\n" << frame_notes[m] << "\n";
    all_rows = all_rows && rows[m].size() == expected;
  }
  std::cout << "load average after: " << load_average() << "\n";
  std::error_code ec;
  fs::remove_all(state, ec);
  return all_rows ? 0 : 1;
}

}  // namespace merge::gui
