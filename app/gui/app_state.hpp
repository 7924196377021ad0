#pragma once
// The model of the Merge Studio GUI, independent of the platform (GLFW window or OSMesa):
//  - Document: the scenario being edited, its file, the dirty flag and the undo/redo stacks of
//    whole-scenario snapshots;
//  - the edit API (edit.cpp): every change of the scenario goes through it, so undo covers every
//    edit. Widgets edit `draft`, a copy made at the start of each frame; commit_edits() turns a
//    changed draft into one undo step (a drag or a typed number is one step while its widget
//    stays active);
//  - PlanWorker (worker.cpp): re-plans and re-simulates in a background thread; every request is
//    tagged with a generation, results of older generations are dropped;
//  - the UI state drawn by draw_ui() (ui.cpp), the same for both platforms.
#include <imgui.h>

#include <atomic>
#include <cfloat>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "merge/dmdp/planner.hpp"
#include "field_labels.hpp"
#include "frame_wake.hpp"
#include "redraw.hpp"
#include "sweep.hpp"
#include "merge/scenario/scenario.hpp"
#include "merge/sim/simulator.hpp"
#include "render/figure_data.hpp"
#include "render/figures.hpp"
#include "render/image.hpp"
#include "render/plot_assets.hpp"
#include "render/plot_style.hpp"

namespace merge::gui {

// ---- Background planning ------------------------------------------------------------------------

/// Where the time of one job went [ms] (0: the stage did not run).
struct StageTimes {
  double estimate_ms = 0;     // validation and Planner::estimate
  double first_plan_ms = 0;   // the first DMDP plan (the preview)
  double dmdp_loop_ms = 0;    // the DMDP closed loop (its plans and the partial outcomes included)
  double dmdp_plans_ms = 0;   // its plans' times (StepRecord::plan_ms summed over both threads)
  int dmdp_plans = 0;         // its planned steps
  double partials_ms = 0;     // building the partial outcomes during the loop
  double idm_loop_ms = 0;     // the IDM closed loop (in parallel with the DMDP one)
  double figures_ms = 0;      // figure data without the value map
  double value_map_ms = 0;    // the value map's plan and heat map
};

/// What the worker computed for one generation of the scenario: the complete result, or a
/// partial one while the job runs (the first plan's trajectory, then the closed loops so far).
struct PlanOutcome {
  std::uint64_t generation = 0;
  scenario::Scenario scenario;     // the scenario it was computed for
  bool ok = false;                 // simulations ran; `figures` is valid
  bool partial = false;            // the job is still running: figures grow
  bool preview = false;            // partial: only the first DMDP plan (its planned trajectory)
  std::string error;               // invalid scenario, refused lattice, ...
  bool has_estimate = false;
  dmdp::StateEstimate estimate;    // states and memory of the first plan
  render::FigureData figures;      // both planners' runs, metrics, value map
  std::optional<sim::Metrics> dmdp_metrics;  // of the complete DMDP run (the sweep plot's point)
  bool value_map_pending = false;  // complete without the value map (its tab was not shown):
                                   // PlanWorker::request_value_map adds it
  double compute_ms = 0;           // [ms] wall time of the job until this outcome
  StageTimes stages;
};

/// How far the running job is, for the status bar.
struct PlanProgress {
  bool running = false;
  std::uint64_t generation = 0;
  std::string stage;           // "estimate", "first plan", "closed loops", "figures", "value map"
  double t_s = 0;              // [s] closed-loop time the DMDP run has reached
  double duration_s = 0;       // [s] sim.duration_s
  std::int64_t states = 0;     // states of the newest plan
};

struct JobRunner;

class PlanWorker {
 public:
  /// Starts the thread (not copyable: it owns it). `wake`, if set, is woken whenever an estimate,
  /// a partial or a finished outcome is there to take.
  explicit PlanWorker(std::shared_ptr<FrameWake> wake = nullptr);
  ~PlanWorker();  // cancels the running job and joins

  /// Replaces any pending request; a running job of an older generation is cancelled at its next
  /// step. Never blocks on a computation. Without `value_map` the complete result has none (it
  /// costs a plan that keeps every value) until request_value_map.
  /// With `first_plan_only` (during a drag) the job ends after its first plan.
  void submit(const scenario::Scenario& s, std::uint64_t generation, bool value_map = true,
              bool first_plan_only = false);
  /// Adds the value map to the last complete result if it is of `generation` and has none: a
  /// new complete outcome follows.
  void request_value_map(std::uint64_t generation);
  /// Stops the pending or running job at its next step; it publishes nothing more.
  void cancel();
  /// The newest finished outcome, if one arrived since the last call (any generation).
  std::optional<PlanOutcome> take();
  /// The newest partial outcome, if one arrived since the last call (any generation).
  std::optional<PlanOutcome> take_partial();
  /// The estimate of the newest job once it is known (before its simulations finish).
  std::optional<PlanOutcome> take_estimate();
  PlanProgress progress() const;
  /// A job is pending or running.
  bool busy() const;
  /// Whether the closed loops plan the next steps ahead on a second thread (the default; the
  /// runs are the same either way, docs/simulation.md).
  void set_plan_ahead(bool on) { plan_ahead_.store(on); }

  /// [ms] the minimum time between two partial outcomes of the closed loops.
  static constexpr double kPartialPeriodMs = 100;

 private:
  friend struct JobRunner;  // one job's stages (worker.cpp)
  void loop();
  bool stopped(std::uint64_t generation) const;
  bool map_only(JobRunner& job);
  void publish_partial(PlanOutcome o);
  void set_progress(const std::string& stage, double t_s, std::int64_t states);
  void wake_frames() const;
  std::shared_ptr<FrameWake> wake_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false, has_job_ = false, running_ = false;
  scenario::Scenario job_;
  std::uint64_t job_gen_ = 0;
  bool job_value_map_ = true;    // the job computes the value map
  bool job_first_only_ = false;  // the job ends after its first plan
  bool job_map_only_ = false;    // the job adds the value map to last_ (worker thread's own)
  std::optional<PlanOutcome> last_;    // the last complete outcome and its runs (worker thread)
  std::vector<sim::Run> last_runs_;
  std::atomic<std::uint64_t> latest_gen_{0}, cancelled_gen_{0};
  std::optional<PlanOutcome> done_, partial_, estimate_;
  PlanProgress progress_;
  dmdp::Planner planner_;  // the estimate and the first plan, reused across jobs
  sim::PlanAhead ahead_;   // the closed loop's plans of the next steps, on a second thread
  std::atomic<bool> plan_ahead_{true};
  std::thread thread_;
};

// ---- Document and UI state ---------------------------------------------------------------------

struct Document {
  scenario::Scenario scenario;
  scenario::Scenario saved;      // as last opened/saved: dirty = scenario != saved
  std::string path;              // "" = untitled
  bool dirty = false;
  std::vector<scenario::Scenario> undo, redo;
};

struct GuiFonts {
  ImFont* ui = nullptr;          // widgets
  ImFont* ui_large = nullptr;    // presentation mode
  render::Fonts plot, plot_large;
  bool text_font = false;        // the fonts of assets/fonts.json (else ImGui's built-in font)
};

struct Playback {
  double t_s = 0;
  bool playing = false;
  double speed = 1.0;  // x real time
};

struct ExportJob {
  bool active = false;
  std::string dir;
  double fps = 20;
  int frame = 0, frames = 0;
  int max_frames = 0;  // 0 = the whole playback
  bool mp4 = true;
  std::string status;
  double resume_t_s = 0;  // [s] the playback time before the export, set again after it
};

enum class Modal { kNone, kError, kOpen, kSaveAs, kQuit, kRecover, kCompare };

/// A press on a speed-limit point: it moves only once the mouse has left the press by a few px.
struct SpeedLimitDrag {
  ImVec2 press{0, 0};           // [px] where the button went down
  double l0_m = 0, v0_mps = 0;  // the point then
  bool moving = false;          // the mouse has moved beyond the click slop
  double press_l_m = 0, press_v_mps = 0;  // the press in the canvas's data (its axes may refit)
};

/// A vehicle pressed in the bird's-eye view or a figure: it moves once the mouse has left the
/// press by a few px.
struct VehicleDrag {
  std::string id;           // "" none
  ImVec2 press{0, 0};       // [px] where the button went down
  double value0 = 0;        // what the drag changes, at the press (position [m] or speed [m/s])
  bool moving = false;      // the mouse has left the click slop
  int speed_change = -1;    // a speed drag: the scripted change whose target speed it sets, or
                            // -1 the initial speed (the speed that governs the line where pressed)
  render::AxisMap map;      // the panel at the press: the mouse's motion is read on its axis
};

/// The vehicles drawn in the bird's-eye view in the last frame, and a vehicle being dragged.
struct BirdseyeState {
  struct Car {
    std::string id;
    ImVec2 min, max;   // [px] its box
    double l0_m = 0;   // its initial position in the scenario the view shows (NaN: not listed)
  };
  std::vector<Car> cars;
  double px_per_m = 1;
  VehicleDrag drag;
};

/// A result pinned as "A" for comparison (pin.cpp).
struct PinnedResult {
  std::uint64_t serial = 0;     // bumped on every pin
  bool active = false;
  render::FigureData a;         // the pinned figure data (no value map)
  std::string source;           // what A is: "the current result" or a file's name
  bool side_by_side = false;    // A and the current result in two panes instead of overlaid
  render::FigureData shown;     // the current result with A's egos appended as ghosts (cached)
  std::uint64_t shown_key = 0;  // what `shown` was built from
};

/// A figure's PNG to write from the next rendered frame (figure_export.cpp).
struct FigurePng {
  std::string path;
  ImVec2 min{0, 0}, max{0, 0};  // [px] its rectangle in the window
  bool pending = false;
};

/// An autosave's lock, held (files.cpp): an open file descriptor with an flock on it, closed
/// (so released) by reset or with the editor's state.
struct FileLock {
  int fd = -1;
  FileLock() = default;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  void reset(int new_fd);  // closes the held descriptor, holds new_fd (-1: none)
};

struct AppState {
  AppState();
  ~AppState();

  Document doc;
  scenario::Scenario draft;     // widgets edit this copy during a frame
  bool gesture_open = false;    // an undo step is open for the active widget
  std::uint64_t generation = 0; // of doc.scenario; bumped on every committed change
  std::shared_ptr<FrameWake> frame_wake;  // woken by the workers (before them: they hold it)
  std::unique_ptr<PlanWorker> worker;
  std::optional<PlanOutcome> result;    // newest accepted outcome (may be older than generation)
  std::optional<PlanOutcome> live;      // partial outcome of planned_generation (drawn over result)
  std::uint64_t planned_generation = 0; // the newest generation sent to the worker
  bool plan_pending = false;            // a change waits for the drag throttle
  bool planned_shown = false;           // an outcome of planned_generation was accepted
  bool planned_first_only = false;      // planned_generation was sent for its first plan only
  std::chrono::steady_clock::time_point last_submit;
  bool cancelled = false;               // the user cancelled planned_generation's job
  PlanProgress progress;                // of the running job (status bar)
  int live_updates = 0;                 // partial outcomes accepted
  std::uint64_t shown_updates = 0;      // outcomes (partial or complete) accepted for drawing
  RedrawGate redraw;                    // which frames the platform rasterises (redraw.hpp)
  std::optional<PlanOutcome> snapshot;  // the document at t = 0, drawn while no result exists
  std::optional<PlanOutcome> estimate;  // estimate of the current generation
  int stale_dropped = 0;                // outcomes dropped because a newer edit existed
  int results_accepted = 0;
  std::string validation_error;         // of doc.scenario, "" when valid
  FieldError field_error;               // the field it names, outlined in the editor
  std::string edited_pointer;           // the field last typed into that sets others (the total
                                        // flow: every lane's), "" none; its errors name it

  // Edit semantics (widgets.cpp).
  struct Typing { ImGuiID id = 0; double value = 0; };
  Typing typing;                        // the number being typed (applies on commit)
  std::pair<ImGuiID, std::string> typing_text;  // the text being typed
  bool own_undo_step = false;           // this frame's edit is an undo step of its own
  FieldScope field_scope;               // the list entries of the widgets being drawn
  std::string edit_note;                // what this frame's edit did, for the status bar
  std::string hover_text;               // the last figure readout shown (scripts read it)

  // Selection and views.
  int selected_vehicle = 0;
  bool scroll_to_selected = false;  // scroll the vehicle list to the selected vehicle once
  int selected_point = -1;      // speed-limit point
  int drag_point = -1;          // speed-limit point being dragged
  SpeedLimitDrag limit_drag;    // where its drag started
  int figure_tab = 0;           // index into kAllFigures, or 6 = metrics
  int metric_names_clipped = 0;  // metrics whose name was wider than its cell (last table drawn)
  std::map<std::string, render::FigureView> views;  // zoom/pan per interactive figure
  double birdseye_span_m = 300; // visible road length of the bird's-eye view
  Playback play;
  bool presentation = false;
  bool want_fullscreen = false; // platform: full screen while presenting (GLFW)
  float ui_scale = 1.0f;
  bool speeds_in_kmh = true;    // the unit of every speed shown or typed (the file keeps m/s)
  bool fonts_dirty = false;     // rebuild fonts (UI scale changed)
  GuiFonts fonts;
  render::PlotAssets assets;    // the assets folder, its theme and fonts (render::load_plot_assets)
  const render::PlotStyle& theme() const { return assets.theme; }

  // Messages and modals.
  std::string status;           // last action ("Saved x.json")
  std::string error_title, error_text;
  Modal modal = Modal::kNone;   // requested modal; the UI opens it
  std::string active_modal;     // title of the modal shown in the last frame ("" none)
  std::string path_input;       // the Open / Save As path field
  std::string replace_armed;    // Save As: the existing file a first Save asked to replace
  bool quit_requested = false;  // ask (unsaved changes) then quit
  bool quit_now = false;        // the platform leaves its loop

  // Files.
  std::vector<std::string> recent;
  std::string state_dir;        // autosaves, recent files, preferences
  double autosave_interval_s = 10;
  std::chrono::steady_clock::time_point last_autosave;
  std::uint64_t autosaved_generation = 0;
  bool autosave_written = false;  // this session wrote the autosave now on disk
  std::string autosave_time;    // shown in the recover prompt
  std::string autosave_of;      // the file the autosave is of, "" an untitled scenario (the prompt)
  std::string orphan_autosave;  // the offered autosave, a crashed editor's (its path without .json)
  FileLock orphan_lock;         // its lock, held while it is offered
  std::string autosave_name;    // this editor's autosave files: autosave-<pid>-<start time, us>
  FileLock instance_lock;       // their lock, held while the editor runs

  // Script support: named item rectangles and plot mappings of the last frame.
  /// An item's rectangle [px], the frame it was drawn in and the clip rectangle it was drawn
  /// under (its panel's visible part: an item scrolled out of view lies outside it).
  struct Rect {
    ImVec2 min, max;
    int frame = 0;
    ImVec2 clip_min{-FLT_MAX, -FLT_MAX}, clip_max{FLT_MAX, FLT_MAX};
  };
  std::map<std::string, Rect> items;
  std::map<std::string, render::AxisMap> plots;
  int frame = 0;
  float frame_dt = 1.0f / 60.0f;
  ImVec2 banner_px{0, 0};  // [px] the outcome banner's width and the tallest it was at that width
  std::map<std::string, std::string> banner_text;  // each planner's banner line, as last drawn
  std::string script_mark;      // set by the script command `mark` (bench --gui reads it)

  // Export and screenshots (filled by the platform after rendering a frame).
  ExportJob exp;
  FigurePng figure_png;
  BirdseyeState birdseye;
  VehicleDrag figure_drag;
  std::size_t figure_pressed_panel = 0;   // the panel of the figure held (its index in the figure)
  render::FigureView figure_view_before;  // the figure's view at the press, restored at the release
  PinnedResult pin;
  std::unique_ptr<PlanWorker> compare_worker;  // plans the file compared with (pin.cpp)
  std::string compare_path;
  SweepSpec sweep_spec;               // the Sweep tab's field and range
  std::unique_ptr<SweepJob> sweep;    // the running or last sweep
  std::uint64_t sweep_checked_generation = ~std::uint64_t{0};  // of sweep_stale
  bool sweep_stale = false;           // the document is no longer the sweep's base or a variant
  std::optional<double> sweep_doc_value;  // the document's value of the swept field (checked with it)
  int sweep_metric = 0;               // the metric plotted
  std::function<render::Image()> capture;  // reads the current framebuffer (top row first)
  std::atomic<int> mp4_state{0};  // 0 none, 1 encoding, 2 done, 3 failed
  std::thread ffmpeg;

  bool offscreen = false;
};

// ---- Edit API (edit.cpp) -----------------------------------------------------------------------

/// Start of a frame: draft = doc.scenario, collect worker results.
void begin_frame(AppState& app);
/// End of a frame: a changed draft becomes the document (one undo step per widget gesture).
void commit_edits(AppState& app, bool gesture_active);
/// An immediate edit from code (menus, scripts): one undo step.
void apply_edit(AppState& app, const std::function<void(scenario::Scenario&)>& fn);
bool undo(AppState& app);
bool redo(AppState& app);
/// Replaces the document (new/open/recover): clears undo, re-plans.
void set_document(AppState& app, const scenario::Scenario& s, const std::string& path,
                  bool dirty);
/// Sends doc.scenario to the worker with a new generation.
void request_plan(AppState& app);
/// Collects finished work; drops stale outcomes.
void poll_worker(AppState& app);
/// The worker is idle and the accepted result is of the current generation (or its job was
/// cancelled).
/// [s] the steady clock the UI times itself with (redraws, script waits).
inline double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool plan_idle(const AppState& app);
/// Stops the running job; the last complete result stays, marked cancelled.
void cancel_plan(AppState& app);
/// The value-map figure is shown: asks the worker for the map the current result left out.
void want_value_map(AppState& app);
inline constexpr int kValueMapTab = 4;  // AppState::figure_tab of the value map
/// [ms] during a widget gesture (a drag) a change is sent to the worker at most this often, and
/// only once the previous one has shown its first plan (or kDragWaitMs passed), so that a drag
/// shows plans while it moves; the last change is always sent.
inline constexpr double kDragSubmitPeriodMs = 100;
inline constexpr double kDragWaitMs = 500;
/// [ms] a drag that holds still this long after its first plan gets the whole job.
inline constexpr double kDragHoldMs = 300;

/// A fresh scenario for File > New: the paper's scenario 1 layout.
scenario::Scenario default_scenario();
/// A new vehicle id not used in s ("v4").
std::string fresh_vehicle_id(const scenario::Scenario& s);

// ---- Files (files.cpp) -------------------------------------------------------------------------

/// Writes text to a temporary file in the same folder, fsyncs it and renames it over `path`.
/// `chunk` (tests) is called after each written chunk of 1 MiB. Returns false with *error.
bool write_atomic(const std::string& path, const std::string& text, std::string* error,
                  const std::function<void(std::size_t)>& chunk = {});
bool open_file(AppState& app, const std::string& path);  // errors go to the error modal
/// The error dialog with `title` and the full `text` (the status bar says `title`).
void show_error(AppState& app, const std::string& title, const std::string& text);
bool save_file(AppState& app, const std::string& path);  // "" = doc.path (Save As if none)
void add_recent(AppState& app, const std::string& path);
void load_state(AppState& app);        // recent files, the speed unit, autosave offer
void save_preferences(AppState& app);  // the speed unit
void maybe_autosave(AppState& app);    // periodic, when dirty; removed when clean again
void recover_autosave(AppState& app);  // opens the offered autosave (a crashed editor's)
void discard_orphaned_autosave(AppState& app);  // deletes the offered autosave
void discard_autosave(AppState& app);  // deletes this editor's autosave
void clean_exit(AppState& app);        // removes this editor's autosave
/// Ends on a signal: a clean exit if nothing is unsaved; else the document autosaved now and
/// this editor's lock released, so that the next editor offers to recover it.
void exit_keeping_work(AppState& app);
std::string default_state_dir();

// ---- The frame (ui.cpp) ------------------------------------------------------------------------

/// Draws one frame of the whole UI (between ImGui::NewFrame and ImGui::Render).
void draw_ui(AppState& app);
/// The colour a drawn frame is cleared to before the UI is rendered: the window background's
/// (the main window draws no background of its own).
ImVec4 frame_clear_colour();
/// After the frame was rendered into the framebuffer: export frames.
void after_render(AppState& app);
/// Loads the fonts of assets/fonts.json (or ImGui's built-in font when none is installed) at the
/// UI scale into the current context's atlas; the platform rebuilds the texture.
void load_fonts(AppState& app);
/// Rebuilds the fonts and the font texture when app.fonts_dirty (call before NewFrame).
void rebuild_fonts_if_needed(AppState& app);
void apply_style(float scale);

/// Records the last ImGui item's rectangle under `name` (for scripts).
void track(AppState& app, const std::string& name);

// ---- A/B comparison (pin.cpp) ------------------------------------------------------------------

void pin_result(AppState& app);  // the current result becomes A
/// Plans the scenario file `path` in the background; its complete result becomes A (errors in
/// the error dialog, naming the file). The document is not touched.
bool compare_with_file(AppState& app, const std::string& path);
/// Takes the comparison file's result when it is ready (every frame).
void poll_compare(AppState& app);
void unpin(AppState& app);
/// The figure data the figures draw: the current result, plus A's egos as ghosts when pinned.
const render::FigureData* display_figures(AppState& app);
/// The metric table with A's columns and the differences (current minus A) after it.
render::MetricTable compared_metrics(const render::MetricTable& now, const render::MetricTable& a);

// ---- Figure export (figure_export.cpp) ---------------------------------------------------------

/// Writes the figure's data as <folder>/<scenario>_<figure>.csv and the figure as .svg, and asks
/// for the PNG, written by write_figure_png after the frame is rendered: each what the item
/// `png_item` shows, the figure `item` (whose view it draws) or, when they differ, its two panes
/// side by side.
void export_figure(AppState& app, render::FigureKind k, const std::string& item,
                   const std::string& png_item);
void write_figure_png(AppState& app);

}  // namespace merge::gui
