#pragma once
// Pieces of draw_ui shared by the UI files (internal to merge_gui).
#include <string>

#include "app_state.hpp"
#include "render/plot_style.hpp"

namespace merge::gui::ui {

/// A slider and a typed-number field for one quantity shown as value*factor (e.g. 3.6 for km/h).
bool num(AppState& app, const char* label, double* v, double lo, double hi, const char* fmt,
         double factor = 1.0);
/// A speed: slider in km/h and a typed field in m/s.
bool speed(AppState& app, const char* label, double* v_mps, double hi_mps);
bool int_field(AppState& app, const char* label, int* v, int lo, int hi);
/// Button + track.
bool button(AppState& app, const char* label, ImVec2 size = ImVec2(0, 0));

void panel_scenario(AppState& app);
void panel_speed_limit(AppState& app);
void panel_planner(AppState& app);

void view_figures(AppState& app);
void view_metrics(AppState& app);
void view_birdseye(AppState& app, ImVec2 size, bool large);
void draw_birdseye(AppState& app, ImDrawList* dl, ImVec2 a, ImVec2 b, bool large);
void playback_bar(AppState& app);
void interactive_figure(AppState& app, render::FigureKind k, const std::string& id, ImVec2 size,
                        bool large);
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
std::string fmt(const char* f, double v);

}  // namespace merge::gui::ui
