// The edit API: every change of the document goes through here (undo/redo, dirty, re-planning).
#include <algorithm>
#include <vector>

#include "app_state.hpp"
#include "field_labels.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace merge::gui {

namespace {
constexpr std::size_t kMaxUndo = 500;

void after_change(AppState& app) {
  app.doc.dirty = !(app.doc.scenario == app.doc.saved);
  try {
    scenario::validate_scenario(app.doc.scenario, "scenario");
    app.validation_error.clear();
    app.field_error = {};
  } catch (const scenario::ScenarioError& e) {
    // Named as on screen ("Vehicle v2 > Speed: must be >= 0"), the pointer in brackets.
    const bool same = app.field_error.pointer == e.pointer();
    app.field_error = field_of_error(app.doc.scenario, e, app.edited_pointer);
    app.field_error.scroll_to = !same;
    // A new error about another vehicle selects it, so that its outlined field is on screen.
    if (!same && app.field_error.vehicle >= 0) app.selected_vehicle = app.field_error.vehicle;
    app.validation_error = on_screen_error(app.field_error, app.speeds_in_kmh);
  }
  const int n = static_cast<int>(app.doc.scenario.vehicles.size());
  if (app.selected_vehicle >= n) app.selected_vehicle = n - 1;
  if (app.selected_vehicle < 0 && n > 0) app.selected_vehicle = 0;
  const int np = static_cast<int>(app.doc.scenario.speed_limit.points.size());
  if (app.selected_point >= np) app.selected_point = -1;
  request_plan(app);
}

void push_undo(AppState& app, const scenario::Scenario& before) {
  app.doc.undo.push_back(before);
  if (app.doc.undo.size() > kMaxUndo) app.doc.undo.erase(app.doc.undo.begin());
  app.doc.redo.clear();
}
}  // namespace

AppState::AppState()
    : frame_wake(std::make_shared<FrameWake>()), worker(std::make_unique<PlanWorker>(frame_wake)) {}

AppState::~AppState() {
  worker.reset();
  if (ffmpeg.joinable()) ffmpeg.join();
}

void begin_frame(AppState& app) {
  poll_worker(app);
  poll_compare(app);
  app.draft = app.doc.scenario;
}

void commit_edits(AppState& app, bool gesture_active) {
  // A committed typed field is one undo step, even when the next field is already active.
  const bool own_step = app.own_undo_step;
  app.own_undo_step = false;
  if (!(app.draft == app.doc.scenario)) {
    if (!app.gesture_open || own_step) {
      push_undo(app, app.doc.scenario);
      app.gesture_open = true;
    }
    app.doc.scenario = app.draft;
    if (own_step) app.gesture_open = false;  // a typed value is planned at once, not as a drag
    app.status = app.edit_note;  // never the last action's ("Undo") after a new edit
    after_change(app);
  }
  app.edit_note.clear();
  if (!gesture_active || own_step) app.gesture_open = false;
}

void apply_edit(AppState& app, const std::function<void(scenario::Scenario&)>& fn) {
  scenario::Scenario s = app.doc.scenario;
  fn(s);
  if (s == app.doc.scenario) return;
  push_undo(app, app.doc.scenario);
  app.gesture_open = false;
  app.doc.scenario = std::move(s);
  app.draft = app.doc.scenario;
  after_change(app);
}

namespace {
/// Undo and redo: the document moves from one stack to the other. Any gesture in progress
/// (an open undo step, a dragged speed-limit point) is dropped.
bool step_history(AppState& app, std::vector<scenario::Scenario>& from,
                  std::vector<scenario::Scenario>& to, const char* label) {
  if (from.empty()) return false;
  to.push_back(app.doc.scenario);
  app.doc.scenario = from.back();
  from.pop_back();
  app.draft = app.doc.scenario;
  app.gesture_open = false;
  app.drag_point = -1;
  after_change(app);
  app.status = label;
  return true;
}
}  // namespace

bool undo(AppState& app) { return step_history(app, app.doc.undo, app.doc.redo, "Undo"); }

bool redo(AppState& app) { return step_history(app, app.doc.redo, app.doc.undo, "Redo"); }

void set_document(AppState& app, const scenario::Scenario& s, const std::string& path,
                  bool dirty) {
  app.doc.scenario = s;
  app.doc.saved = dirty ? scenario::Scenario{} : s;
  app.doc.path = path;
  app.doc.undo.clear();
  app.doc.redo.clear();
  app.draft = s;
  app.gesture_open = false;
  app.selected_vehicle = s.vehicles.empty() ? -1 : 0;
  app.selected_point = -1;
  app.drag_point = -1;
  app.views.clear();
  app.play = Playback{};
  after_change(app);
  app.doc.dirty = dirty;
}

namespace {
// Sends the current generation to the worker (the running job is cancelled at its next step).
// During a gesture only the first plan is computed (the closed loops would be cancelled by the
// next change anyway); the whole job follows when the gesture ends or holds still.
void submit_plan(AppState& app, bool first_plan_only) {
  app.worker->submit(app.doc.scenario, app.generation, app.figure_tab == kValueMapTab,
                     first_plan_only);
  const bool same = app.planned_generation == app.generation;
  app.planned_generation = app.generation;
  app.planned_first_only = first_plan_only;
  app.last_submit = std::chrono::steady_clock::now();
  app.plan_pending = false;
  app.cancelled = false;
  if (same) return;  // the whole job of a first plan shown: keep showing it
  app.planned_shown = false;
  app.live.reset();
}

double ms_since_submit(const AppState& app) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                   app.last_submit).count();
}

// During a gesture a change waits (docs: kDragSubmitPeriodMs, kDragWaitMs).
bool throttled(const AppState& app) {
  if (!app.gesture_open) return false;
  const double ms = ms_since_submit(app);
  return ms < kDragSubmitPeriodMs || (!app.planned_shown && ms < kDragWaitMs);
}
}  // namespace

void request_plan(AppState& app) {
  ++app.generation;
  app.estimate.reset();
  if (app.validation_error.empty()) {
    // A drag re-plans while it moves, throttled; poll_worker sends what is left.
    if (throttled(app)) app.plan_pending = true;
    else submit_plan(app, app.gesture_open);
  } else {
    PlanOutcome o;  // an invalid scenario is not planned: show why instead
    o.generation = app.generation;
    o.scenario = app.doc.scenario;
    o.error = app.validation_error;
    // The last figures stay visible (marked stale), drawn with the scenario they are of.
    const PlanOutcome* last = app.live ? &*app.live : (app.result ? &*app.result : nullptr);
    if (last != nullptr && !last->figures.egos.empty()) {
      o.figures = last->figures;
      o.scenario = last->scenario;
    }
    submit_plan(app, app.gesture_open);  // cancels the running job
    app.result = std::move(o);
  }
}

void poll_worker(AppState& app) {
  if (app.plan_pending && !throttled(app)) submit_plan(app, app.gesture_open);
  if (app.planned_first_only && !app.plan_pending && !app.cancelled &&
      (!app.gesture_open || (app.planned_shown && ms_since_submit(app) >= kDragHoldMs)))
    submit_plan(app, false);  // the whole job of the drag's value, held still or released
  app.progress = app.worker->progress();
  if (auto e = app.worker->take_estimate()) {
    if (e->generation == app.planned_generation) app.estimate = std::move(e);
  }
  if (auto p = app.worker->take_partial()) {
    if (p->generation == app.planned_generation && !app.cancelled) {
      app.live = std::move(p);
      app.planned_shown = true;
      ++app.live_updates;
      ++app.shown_updates;
    } else {
      ++app.stale_dropped;
    }
  }
  if (auto r = app.worker->take()) {
    if (r->generation != app.planned_generation || app.cancelled) {
      ++app.stale_dropped;
      return;
    }
    app.live.reset();
    app.planned_shown = true;
    ++app.shown_updates;
    if (!r->ok && app.result && r->figures.egos.empty() && !app.result->figures.egos.empty()) {
      r->figures = app.result->figures;  // a refusal keeps the last figures (marked stale)
      r->scenario = app.result->scenario;
    }
    app.result = std::move(r);
    ++app.results_accepted;
    double end = 0;
    for (const auto& eg : app.result->figures.egos)
      if (!eg.t_s.empty()) end = std::max(end, eg.t_s.back());
    app.play.t_s = std::min(app.play.t_s, end);
  }
}

bool plan_idle(const AppState& app) {
  if (app.plan_pending || app.worker->busy() || app.compare_worker) return false;
  return (app.result && app.result->generation == app.generation) ||
         (app.cancelled && app.planned_generation == app.generation);
}

void want_value_map(AppState& app) {
  if (app.result && app.result->value_map_pending && app.result->generation == app.generation &&
      !app.cancelled && !app.worker->busy())
    app.worker->request_value_map(app.generation);
}

void cancel_plan(AppState& app) {
  if (app.cancelled || plan_idle(app)) return;
  app.worker->cancel();
  app.plan_pending = false;
  app.planned_generation = app.generation;  // a pending drag value is cancelled too
  app.cancelled = true;
  app.live.reset();
  app.status = "Cancelled: the figures show the last complete result";
}

scenario::Scenario default_scenario() {
  scenario::Scenario s;
  s.name = "untitled";
  s.description = "A new scenario.";
  s.road.merge_start_m = 200;
  s.road.merge_by_m = 250;
  s.road.lane_end_m = 550;
  s.road.target_lane_speed_limit_mps = 27.78;
  s.speed_limit = dmdp::SpeedLimit::constant(27.78);
  s.ego.v_mps = 22.22;
  for (int i = 0; i < 3; ++i) {
    scenario::Vehicle v;
    v.id = std::to_string(i + 1);
    v.id.insert(v.id.begin(), 'v');  // not "v" + ...: GCC 12 warns falsely (-Wrestrict)
    v.l_m = 50.0 - 80.0 * i;
    v.v_mps = 22.22;
    v.zones.offsets = {-35, -15, 15, 35};
    s.vehicles.push_back(v);
  }
  return s;
}

std::string fresh_vehicle_id(const scenario::Scenario& s) {
  for (int i = 1;; ++i) {
    std::string id = std::to_string(i);
    id.insert(id.begin(), 'v');  // not "v" + ...: GCC 12 warns falsely (-Wrestrict) on that
    if (std::none_of(s.vehicles.begin(), s.vehicles.end(),
                     [&](const scenario::Vehicle& v) { return v.id == id; }))
      return id;
  }
}

}  // namespace merge::gui
