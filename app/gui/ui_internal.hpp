#pragma once
// Pieces of draw_ui shared by the UI files (internal to merge_gui).
#include <initializer_list>
#include <string>

#include "app_state.hpp"
#include "render/plot_style.hpp"

namespace merge::gui::ui {

/// km/h per m/s.
inline constexpr double kKmhPerMps = 3.6;
/// A press that moves less than this (times the UI scale) before its release is a click: it
/// selects; only a drag beyond it moves what was pressed (the editors of figures and views).
inline constexpr float kDragSlopPx = 5.0f;

/// A slider and a typed-number field for one quantity shown as value*factor (e.g. 3.6 for km/h).
bool num(AppState& app, const char* label, double* v, double lo, double hi, const char* fmt,
         double factor = 1.0);
/// A speed: slider and typed field in the UI's speed unit (km/h or m/s, the View menu).
bool speed(AppState& app, const char* label, double* v_mps, double hi_mps);
/// The unit speeds are shown and typed in: value shown = v [m/s] * factor.
struct SpeedUnit {
  double factor;
  const char *name, *slider_format, *field_format;
};
SpeedUnit speed_unit(const AppState& app);
bool int_field(AppState& app, const char* label, int* v, int lo, int hi);
/// A typed number alone (tables): applies on Enter or focus loss. `unit` is the values' unit
/// (typed_number.hpp: it may be typed after the number), `name` names the field in a refusal.
bool typed_number(AppState& app, const char* id, double* v, const char* fmt, const char* unit = "",
                  const char* name = nullptr);
bool typed_integer(AppState& app, const char* id, std::int64_t* v);
/// A text field that applies on Enter or focus loss; `name` is its name for scripts and errors.
bool text_field(AppState& app, const char* name, const char* label, std::string* text,
                const char* hint = nullptr);
/// The widget named `name`, drawn in the current field scope, is the one the error is about.
bool is_error_field(const AppState& app, const std::string& name);
/// When it is: a red outline from `min` to the last item's corner, the reason as its tooltip.
void mark_error(AppState& app, const std::string& name, ImVec2 min);
/// Button + track.
bool button(AppState& app, const char* label, ImVec2 size = ImVec2(0, 0));
/// A drop-down of `options` (as wide as the sliders), `*index` the chosen one; true when it
/// changed. Tracked as `label`, its open list's entries as "label:option" (for scripts).
bool choice(AppState& app, const char* label, int* index, std::initializer_list<const char*> options);

void panel_scenario(AppState& app);
void panel_speed_limit(AppState& app);
void panel_planner(AppState& app);
void panel_sweep(AppState& app);
void panel_traffic(AppState& app);  // panel_traffic.cpp

void view_figures(AppState& app);
/// Above the figures: each planner's outcome in one line, errors in full.
void outcome_banner(AppState& app);
void view_metrics(AppState& app);
void view_birdseye(AppState& app, ImVec2 size, bool large);
void draw_birdseye(AppState& app, ImDrawList* dl, ImVec2 a, ImVec2 b, bool large);
/// The mouse on the bird's-eye view: select a vehicle, drag it (its position), Ctrl+wheel its speed.
void edit_birdseye(AppState& app, bool hovered, bool active);
/// What a vehicle's line in a figure shows, and what dragging it changes.
enum class TrackQuantity { kPosition, kSpeed };
/// The mouse on the position-time (kPosition) or velocity-time (kSpeed) figure (`pressed`,
/// `active`: its item's state): a vehicle's line selects it, dragging it up or down changes the
/// vehicle's start position (0.5 m steps) or speed (whole steps of the UI's unit). True while
/// the press belongs to a vehicle (no panning then).
bool edit_vehicle_figure(AppState& app, const render::FigureData& d, const render::AxisMap& map,
                         render::FigureView& view, bool pressed, bool active, TrackQuantity q);
/// Records a drawn rectangle [px] under `name` in app.items, with the current window's clip
/// rectangle (scripts and tests find it there).
void record_rect(AppState& app, const std::string& name, ImVec2 min, ImVec2 max);
/// The index in the draft of the listed vehicle `id` ("" or not listed: -1, e.g. SUMO's traffic).
int vehicle_index(const scenario::Scenario& s, const std::string& id);
/// The number on a speed-limit sign: whole km/h, or one decimal where the limit is not whole.
std::string speed_sign_text(double v_kmh);
/// ys(t), linear between the samples of the sorted ts, clamped at the ends; NaN when empty.
double interp(const std::vector<double>& ts, const std::vector<double>& ys, double t);
void playback_bar(AppState& app);
void interactive_figure(AppState& app, render::FigureKind k, const std::string& id, ImVec2 size,
                        bool large);
/// What the editor draws over a figure laid out in [p0, p1]: the playback line and, on the
/// current result's figure (`current`), the badge saying it is stale or partial.
void draw_figure_overlays(const AppState& app, render::FigureKind k, ImDrawList* dl,
                          const render::FigureLayout& layout, const render::PlotStyle& st, ImVec2 p0,
                          ImVec2 p1, bool current);
/// Side by side in a region of `avail` px: a title line above each pane, A's pane left of the
/// current one, `gap_px` apart; both drawn at `limits` (the view app.views[id] where the user
/// set one, else what holds both results), their plot areas of the same size.
struct SideBySide {
  render::FigureView limits;
  std::string title_a, title_now;       // the title lines: "A: <source>", "Current: <file>"
  ImVec2 size_a{0, 0}, size_now{0, 0};  // [px] each pane's figure, below its title line
  float gap_px = 0, title_px = 0;       // [px]
  float x_now_px = 0;                   // [px] the current pane's left, from the region's
};
SideBySide side_by_side_layout(const AppState& app, render::FigureKind k, const std::string& id,
                               ImVec2 avail);
/// A figure that cannot be drawn: white, `msg` centred.
void draw_placeholder(ImDrawList* dl, ImVec2 p0, ImVec2 p1, const char* msg);
void draw_presentation(AppState& app);
void advance_playback(AppState& app);
double play_end(const AppState& app);

render::PlotStyle plot_style(const AppState& app, bool large);
/// The outcome drawn: the partial one of the job running, else the last complete one; nullptr
/// when there is none.
const PlanOutcome* shown(const AppState& app);
/// The figure data to draw (of shown(app)), or nullptr.
const render::FigureData* figures(const AppState& app);
/// The badge of figures older or less than the current edit ("" when current and complete).
std::string stale_badge(const AppState& app);
void spinner(float radius, std::uint32_t colour);
/// printf of one number; a number that rounds to zero loses its sign ("0.00", not "-0.00").
std::string fmt(const char* f, double v);

}  // namespace merge::gui::ui
