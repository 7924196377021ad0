// The edit API: every change of the document goes through here (undo/redo, dirty, re-planning).
#include <algorithm>
#include <vector>

#include "app_state.hpp"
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
    app.field_error = field_of_pointer(app.doc.scenario, e.pointer(), e.reason());
    app.field_error.scroll_to = !same;
    // A new error about another vehicle selects it, so that its outlined field is on screen.
    if (!same && app.field_error.vehicle >= 0) app.selected_vehicle = app.field_error.vehicle;
    app.validation_error = app.field_error.where + ": " + e.reason();
    if (app.field_error.where != e.pointer() && !e.pointer().empty())
      app.validation_error += " (" + e.pointer() + ")";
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

AppState::AppState() : worker(std::make_unique<PlanWorker>()) {}

AppState::~AppState() {
  worker.reset();
  if (ffmpeg.joinable()) ffmpeg.join();
}

void begin_frame(AppState& app) {
  poll_worker(app);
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

void request_plan(AppState& app) {
  ++app.generation;
  app.estimate.reset();
  if (app.validation_error.empty()) {
    app.worker->submit(app.doc.scenario, app.generation);
  } else {
    PlanOutcome o;  // an invalid scenario is not planned: show why instead
    o.generation = app.generation;
    o.scenario = app.doc.scenario;
    o.error = app.validation_error;
    if (app.result && app.result->ok) {  // keep the last figures visible
      o.figures = app.result->figures;
      o.ok = false;
    }
    app.worker->submit(app.doc.scenario, app.generation);  // cancels the running job
    app.result = std::move(o);
  }
}

void poll_worker(AppState& app) {
  if (auto e = app.worker->take_estimate()) {
    if (e->generation == app.generation) app.estimate = std::move(e);
  }
  if (auto r = app.worker->take()) {
    if (r->generation != app.generation) {
      ++app.stale_dropped;
      return;
    }
    if (!r->ok && app.result && app.result->ok && r->figures.egos.empty())
      r->figures = app.result->figures;  // a refusal keeps the last figures (marked stale)
    app.result = std::move(r);
    ++app.results_accepted;
    double end = 0;
    for (const auto& eg : app.result->figures.egos)
      if (!eg.t_s.empty()) end = std::max(end, eg.t_s.back());
    app.play.t_s = std::min(app.play.t_s, end);
  }
}

bool plan_idle(const AppState& app) {
  return !app.worker->busy() && app.result && app.result->generation == app.generation;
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
