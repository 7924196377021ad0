// The outcome at a glance, above the figures: one line per planner (merged where and when with
// its gaps, or why not; fallbacks; safety flags; cautions after the merge), and the reason in
// full when nothing could be planned (an invalid field, a refused lattice, a failed run).
#include <imgui.h>

#include <algorithm>

#include "ui_internal.hpp"

namespace merge::gui::ui {

namespace {

constexpr ImU32 kError = IM_COL32(190, 30, 30, 255);
constexpr ImU32 kWarn = IM_COL32(150, 80, 0, 255);

// A small square in the planner's colour, then its line of text (`previous`: the outcome shown
// is of the edit before the current one).
void planner_line(AppState& app, const render::EgoTrack& e, std::uint32_t colour, bool previous) {
  const float h = ImGui::GetTextLineHeight();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + h * 0.2f),
                                            ImVec2(p.x + h * 0.6f, p.y + h * 0.8f), colour);
  ImGui::Dummy(ImVec2(h * 0.8f, h));
  ImGui::SameLine(0, 0);
  const bool unsafe = !e.safety_note.empty();
  const bool caution = !e.caution_note.empty();
  const bool coloured = unsafe || caution || !e.merged;
  if (coloured) ImGui::PushStyleColor(ImGuiCol_Text, unsafe ? kError : kWarn);
  std::string text = e.planner + (previous ? " (previous edit): " : ": ") + e.outcome;
  if (unsafe) text += "; UNSAFE: " + e.safety_note;
  if (caution) text += "; caution: " + e.caution_note;
  ImGui::TextWrapped("%s", text.c_str());
  if (coloured) ImGui::PopStyleColor();
  app.banner_text[e.planner] = text;
  track(app, "outcome:" + e.planner);
}

}  // namespace

void outcome_banner(AppState& app) {
  const std::string& why = !app.validation_error.empty()
                               ? app.validation_error
                               : (app.result && !app.result->error.empty() ? app.result->error : "");
  if (!why.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kError);
    ImGui::TextWrapped("%s%s", app.validation_error.empty() ? "" : "Not planned: ", why.c_str());
    ImGui::PopStyleColor();
    track(app, "outcome:error");
  }
  app.banner_text.clear();
  const render::FigureData* d = figures(app);
  if (d == nullptr) return;
  // As tall whatever it says (a line a planner, some wrapped), so that the figures below do not
  // move while an edit's results stream in (nor under a drag in them): as tall as it has been at
  // this width.
  const std::size_t planners =
      std::max(d->egos.size(), app.result ? app.result->figures.egos.size() : std::size_t{0});
  const float width = ImGui::GetContentRegionAvail().x;
  if (app.banner_px.x != width) app.banner_px = ImVec2(width, 0);
  const float top = ImGui::GetCursorPosY();
  const float height = std::max(app.banner_px.y, static_cast<float>(std::max<std::size_t>(1, planners)) *
                                                     ImGui::GetTextLineHeightWithSpacing());
  if (shown(app)->partial) {  // no verdict on a run in progress or on the first plan alone
    ImGui::TextDisabled("Outcome: simulating (%s shown)...",
                        shown(app)->preview ? "the first plan" : "the runs so far");
  } else {
    const bool previous = shown(app)->generation != app.generation;
    const render::PlotStyle& st = app.theme();
    for (std::size_t i = 0; i < d->egos.size(); ++i)
      planner_line(app, d->egos[i], st.ego(static_cast<int>(i), d->egos[i].planner.c_str()).colour,
                   previous);
  }
  const float used = ImGui::GetCursorPosY() - top;
  if (used < height) ImGui::Dummy(ImVec2(0, height - used - ImGui::GetStyle().ItemSpacing.y));
  app.banner_px.y = std::max(height, used);
}

}  // namespace merge::gui::ui
