// A/B comparison: a result pinned as "A" stays on screen while the scenario is edited; every
// figure draws A's egos faint and dashed under the current ones, and the Metrics tab gives A's
// values and the differences (current minus A). A is the current result, or another scenario
// file's, planned in the background by a worker of its own.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "merge/scenario/scenario_io.hpp"

#include "ui_internal.hpp"

namespace merge::gui {

namespace {

// The number a metric's text starts with ("24.1 / 1.5" -> 24.1); false when it has none.
bool leading_number(const std::string& text, double* v) {
  const char* s = text.c_str();
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s;
}

// The decimals of the number a metric's text starts with ("24.10 m" -> 2, "182" -> 0).
int decimals_of(const std::string& text) {
  const auto dot = text.find('.');
  if (dot == std::string::npos || text.find_first_not_of("+-0123456789") < dot) return 0;
  const auto end = text.find_first_not_of("0123456789", dot + 1);
  return static_cast<int>((end == std::string::npos ? text.size() : end) - dot - 1);
}

// The difference of two metric texts, with as many decimals as the more precise of them: a count
// stays whole ("+182"), a time in tenths keeps tenths.
std::string delta_text(const std::string& now, const std::string& a) {
  double x = 0, y = 0;
  if (!leading_number(now, &x) || !leading_number(a, &y)) return now == a ? "" : "changed";
  const int d = std::min(3, std::max(decimals_of(now), decimals_of(a)));
  char b[32];
  std::snprintf(b, sizeof b, "%+.*f", d, x - y);
  return b;
}

void pin_figures(AppState& app, const render::FigureData& d, const std::string& source) {
  app.pin.a = d;
  app.pin.a.value_map = {};  // not drawn for A: a plan's map is not a comparison
  app.pin.a.has_value_map = false;
  for (render::EgoTrack& e : app.pin.a.egos) e.planner = "A: " + e.planner;  // in every figure
  app.pin.active = true;
  app.pin.source = source;
  ++app.pin.serial;
}

}  // namespace

void pin_result(AppState& app) {
  const render::FigureData* d = ui::figures(app);
  if (d == nullptr) return;
  pin_figures(app, *d, "the pinned result");  // the current one until the next edit
  app.status = "Pinned the current result as A";
}

void unpin(AppState& app) {
  app.pin = PinnedResult{};
  app.compare_worker.reset();
  app.status = "Unpinned A";
}

bool compare_with_file(AppState& app, const std::string& path) {
  try {
    const scenario::Scenario s = scenario::load_scenario(path);  // read and validated
    app.compare_worker = std::make_unique<PlanWorker>(app.frame_wake);
    app.compare_worker->submit(s, 1, /*value_map=*/false);
    app.compare_path = path;
    app.status = "Planning " + path + " to compare with...";
    return true;
  } catch (const std::exception& e) {
    show_error(app, "Cannot compare with the scenario", e.what());
  }
  return false;
}

void poll_compare(AppState& app) {
  if (!app.compare_worker) return;
  app.compare_worker->take_partial();  // only the complete result is pinned
  std::optional<PlanOutcome> r = app.compare_worker->take();
  if (!r) return;
  app.compare_worker.reset();
  const std::string name = std::filesystem::path(app.compare_path).filename().string();
  if (!r->ok) {
    show_error(app, "Cannot compare with the scenario", app.compare_path + ": " + r->error);
    return;
  }
  pin_figures(app, r->figures, name);
  app.status = "Pinned " + name + " as A";
}

const render::FigureData* display_figures(AppState& app) {
  const render::FigureData* d = ui::figures(app);
  if (d == nullptr || !app.pin.active) return d;
  PinnedResult& p = app.pin;
  const std::uint64_t key = (static_cast<std::uint64_t>(app.shown_updates) << 20) ^
                            (d->egos.empty() ? 0 : d->egos[0].t_s.size()) ^ (p.serial << 40);
  if (p.shown_key != key || p.shown.egos.empty()) {
    p.shown = *d;
    for (render::EgoTrack e : p.a.egos) {
      e.ghost = true;
      e.unsafe_t_s.clear();  // A's flags are in its own banner; here only its path
      e.unsafe_l_m.clear();
      p.shown.egos.push_back(std::move(e));
    }
    p.shown_key = key;
  }
  p.shown.highlight_vehicle_id = d->highlight_vehicle_id;
  return &p.shown;
}

render::MetricTable compared_metrics(const render::MetricTable& now, const render::MetricTable& a) {
  render::MetricTable t;
  t.columns = now.columns;
  for (const auto& c : a.columns) t.columns.push_back("A: " + c);
  for (const auto& c : now.columns) t.columns.push_back("\xce\x94 " + c);  // Δ
  for (const auto& r : now.rows) {
    render::MetricTable::Row row = r;
    const render::MetricTable::Row* ar = nullptr;
    for (const auto& x : a.rows)
      if (x.name == r.name) ar = &x;
    for (std::size_t i = 0; i < a.columns.size(); ++i)
      row.values.push_back(ar != nullptr && i < ar->values.size() ? ar->values[i] : "");
    for (std::size_t i = 0; i < r.values.size(); ++i)
      row.values.push_back(ar != nullptr && i < ar->values.size() ? delta_text(r.values[i], ar->values[i]) : "");
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace merge::gui
