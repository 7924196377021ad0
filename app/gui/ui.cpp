// draw_ui: the frame of the whole window (menu, editor, views, status bar, modals, shortcuts),
// the same for the GLFW window and the offscreen driver.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "keys.hpp"
#include "ui_internal.hpp"

namespace fs = std::filesystem;

namespace merge::gui {

void track(AppState& app, const std::string& name) {
  auto& r = app.items[name];
  r.min = ImGui::GetItemRectMin();
  r.max = ImGui::GetItemRectMax();
  r.frame = app.frame;
  r.clip_min = ImGui::GetWindowDrawList()->GetClipRectMin();
  r.clip_max = ImGui::GetWindowDrawList()->GetClipRectMax();
}

namespace {

// The least height of the editor's bird's-eye view at UI scale 1 [px], times the UI scale: the
// readout above the road, the two lanes, a speed-limit sign under the ramp and the ruler (at
// scale 1.5 on 1600x900 the lanes are then a little thinner than 22 px, and the figures above
// keep room for their legends).
constexpr float kBirdseyeMinHeightPx = 175.0f;

bool ffmpeg_available() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\'') r += "'\\''";
    else r += c;
  }
  return r + "'";
}

std::string file_label(const AppState& app) {
  const std::string name = app.doc.path.empty() ? "untitled" : fs::path(app.doc.path).filename().string();
  return name + (app.doc.dirty ? " *" : "");
}

void do_new(AppState& app) { set_document(app, default_scenario(), "", false); }

void start_open(AppState& app, Modal m = Modal::kOpen) {
  app.path_input = app.doc.path.empty() ? (fs::current_path() / "").string() : app.doc.path;
  app.modal = m;
}
// Save as proposes a file that does not exist yet, next to the open one ("<name>-copy.json"),
// never the open file itself: Enter alone cannot overwrite anything.
std::string proposed_save_path(const AppState& app) {
  const bool untitled = app.doc.path.empty();
  const fs::path dir = untitled ? fs::current_path() : fs::path(app.doc.path).parent_path();
  const std::string& name = app.doc.scenario.name;
  const std::string stem = untitled ? (name.empty() ? "scenario" : name)
                                    : fs::path(app.doc.path).stem().string() + "-copy";
  std::error_code ec;
  for (int i = 1;; ++i) {
    std::string file = stem;
    if (i > 1) file += '-' + std::to_string(i);
    const fs::path p = dir / (file + ".json");
    if (!fs::exists(p, ec)) return p.string();
  }
}

void start_save_as(AppState& app) {
  app.path_input = proposed_save_path(app);
  app.replace_armed.clear();
  app.modal = Modal::kSaveAs;
}

void shortcuts(AppState& app) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool typing = ImGui::IsAnyItemActive();
  if (io.KeyCtrl && !typing) {
    if (ImGui::IsKeyPressed(keys::kZ, false)) {
      if (io.KeyShift) redo(app);
      else undo(app);
    }
    if (ImGui::IsKeyPressed(keys::kY, false)) redo(app);
  }
  if (io.KeyCtrl) {
    if (ImGui::IsKeyPressed(keys::kS, false)) {
      if (io.KeyShift) start_save_as(app);
      else save_file(app, "");
    }
    if (ImGui::IsKeyPressed(keys::kO, false)) start_open(app);
    if (ImGui::IsKeyPressed(keys::kN, false)) do_new(app);
    if (ImGui::IsKeyPressed(keys::kQ, false)) app.quit_requested = true;
  }
  if (ImGui::IsKeyPressed(keys::kF11, false) || ImGui::IsKeyPressed(keys::kF5, false)) {
    app.presentation = !app.presentation;
    app.want_fullscreen = app.presentation;
  }
  if (app.presentation && ImGui::IsKeyPressed(keys::kEscape, false)) {
    app.presentation = false;
    app.want_fullscreen = false;
  }
  if (!typing && !io.WantTextInput && ImGui::IsKeyPressed(keys::kSpace, false)) {
    app.play.playing = !app.play.playing;
    if (app.play.playing && app.play.t_s >= ui::play_end(app)) app.play.t_s = 0;
  }
}

void start_export_here(AppState& app) {
  fs::path base = app.doc.path.empty() ? fs::current_path() : fs::path(app.doc.path).parent_path();
  const std::string name = app.doc.scenario.name.empty() ? "playback" : app.doc.scenario.name;
  app.exp = ExportJob{};
  app.exp.resume_t_s = app.play.t_s;
  app.exp.dir = (base / (name + "_frames")).string();
  app.exp.active = true;
  app.exp.frames = 0;  // computed in after_render
  app.exp.frame = -2;  // two warm-up frames
}

void menu(AppState& app) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New", "Ctrl+N")) do_new(app);
    if (ImGui::MenuItem("Open...", "Ctrl+O")) start_open(app);
    if (ImGui::BeginMenu("Open recent", !app.recent.empty())) {
      for (const auto& r : std::vector<std::string>(app.recent))
        if (ImGui::MenuItem(r.c_str())) open_file(app, r);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Compare with file...")) start_open(app, Modal::kCompare);
    track(app, "Compare with file...");
    if (ImGui::MenuItem("Save", "Ctrl+S")) save_file(app, "");
    if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) start_save_as(app);
    ImGui::Separator();
    if (ImGui::MenuItem("Export playback (PNG frames, MP4)", nullptr, false, ui::figures(app) != nullptr))
      start_export_here(app);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) app.quit_requested = true;
    ImGui::EndMenu();
  }
  track(app, "menu:File");
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, !app.doc.undo.empty())) undo(app);
    if (ImGui::MenuItem("Redo", "Ctrl+Y", false, !app.doc.redo.empty())) redo(app);
    ImGui::EndMenu();
  }
  track(app, "menu:Edit");
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Presentation mode", "F11", app.presentation)) {
      app.presentation = !app.presentation;
      app.want_fullscreen = app.presentation;
    }
    const bool was_kmh = app.speeds_in_kmh;
    if (ImGui::MenuItem("Speeds in km/h", nullptr, app.speeds_in_kmh)) app.speeds_in_kmh = true;
    track(app, "Speeds in km/h");
    if (ImGui::MenuItem("Speeds in m/s", nullptr, !app.speeds_in_kmh)) app.speeds_in_kmh = false;
    track(app, "Speeds in m/s");
    if (was_kmh != app.speeds_in_kmh) {
      save_preferences(app);  // kept for the next start
      if (!app.validation_error.empty())  // its speeds in the new unit
        app.validation_error = on_screen_error(app.field_error, app.speeds_in_kmh);
    }
    float s = app.ui_scale;
    ImGui::SetNextItemWidth(140);
    ImGui::SliderFloat("UI scale", &s, 0.75f, 2.5f, "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) {
      app.ui_scale = s;
      app.fonts_dirty = true;
    }
    ImGui::EndMenu();
  }
  track(app, "menu:View");
  ImGui::EndMainMenuBar();
}

// While a job runs: a Cancel button (first: it stays where it is while the text changes), its
// stage, the closed-loop time reached, the states of the current plan.
void plan_progress(AppState& app) {
  ui::spinner(6 * app.ui_scale, app.theme().palette.blue);
  ImGui::SameLine();
  if (ui::button(app, "Cancel##plan")) cancel_plan(app);
  ImGui::SameLine();
  const PlanProgress& p = app.progress;
  if (!p.running || p.generation != app.planned_generation) {
    ImGui::TextUnformatted("Planning and simulating in the background...");
  } else if (p.stage == "closed loops") {
    ImGui::Text("Simulating: t = %.1f / %.0f s, %.2f M states a plan", p.t_s, p.duration_s,
                static_cast<double>(p.states) * 1e-6);
  } else if (p.states > 0) {
    ImGui::Text("Planning: %s (%.2f M states)", p.stage.c_str(),
                static_cast<double>(p.states) * 1e-6);
  } else {
    ImGui::Text("Planning: %s", p.stage.c_str());
  }
}

void status_bar(AppState& app, float y, float h) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, y));
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, h));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::TextUnformatted(file_label(app).c_str());
  track(app, "status:file");
  ImGui::SameLine(0, 30);
  if (!app.validation_error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(190, 30, 30, 255));
    ImGui::Text("Invalid: %s", app.validation_error.c_str());
    ImGui::PopStyleColor();
  } else if (!plan_idle(app)) {
    plan_progress(app);
  } else if (app.cancelled) {
    ImGui::TextUnformatted("Cancelled: the figures show the last complete result");
  } else if (app.result && !app.result->error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(190, 30, 30, 255));
    ImGui::Text("%s", app.result->error.c_str());
    ImGui::PopStyleColor();
  } else if (app.result) {
    ImGui::Text("Plans up to date (%.1f s)", app.result->compute_ms / 1000.0);
    // Never silent: an unsafe outcome of either planner is named here.
    for (const auto& e : app.result->figures.egos) {
      if (e.safety_note.empty()) continue;
      ImGui::SameLine(0, 20);
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(200, 0, 0, 255));
      ImGui::Text("UNSAFE %s: %s", e.planner.c_str(), e.safety_note.c_str());
      ImGui::PopStyleColor();
    }
  }
  if (app.exp.active || !app.exp.status.empty()) {
    ImGui::SameLine(0, 30);
    ImGui::TextUnformatted(app.exp.status.c_str());
  }
  ImGui::SameLine(0, 30);
  ImGui::TextDisabled("%s", app.status.c_str());
  ImGui::End();
}

// What a path dialog does with the file chosen.
enum class PathAction { kOpen, kSave, kCompare };

// Opens the file (kOpen) or pins its result as A (kCompare).
void take_file(AppState& app, PathAction action, const std::string& path) {
  if (action == PathAction::kCompare) compare_with_file(app, path);
  else open_file(app, path);
}

// The JSON files next to the typed path (a double-click takes one, except when saving), and the
// recent files.
void file_list(AppState& app, PathAction action) {
  const bool save = action == PathAction::kSave;
  fs::path dir = fs::path(app.path_input);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) dir = dir.parent_path();
  if (dir.empty()) dir = fs::current_path();
  // The list is opaque: the figures behind the dialog must not show through it.
  ImGui::PushStyleColor(ImGuiCol_ChildBg, ImGui::GetStyleColorVec4(ImGuiCol_FrameBg));
  ImGui::BeginChild("##files", ImVec2(0, 200 * app.ui_scale), true);
  ImGui::PopStyleColor();
  ImGui::TextDisabled("%s", dir.string().c_str());
  if (fs::is_directory(dir, ec)) {
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory(ec) || e.path().extension() == ".json") entries.push_back(e.path());
    std::sort(entries.begin(), entries.end());
    if (ImGui::Selectable("../")) app.path_input = (dir.parent_path() / "").string();
    for (const auto& p : entries) {
      const bool is_dir = fs::is_directory(p, ec);
      const std::string name = p.filename().string() + (is_dir ? "/" : "");
      if (ImGui::Selectable(name.c_str(), app.path_input == p.string(), ImGuiSelectableFlags_AllowDoubleClick)) {
        app.path_input = is_dir ? (p / "").string() : p.string();
        if (!is_dir && !save && ImGui::IsMouseDoubleClicked(0)) {
          ImGui::CloseCurrentPopup();
          take_file(app, action, p.string());
        }
      }
      track(app, "file:" + name);
    }
  }
  if (!save && !app.recent.empty()) {
    ImGui::Separator();
    ImGui::TextDisabled("Recent files");
    for (const auto& r : std::vector<std::string>(app.recent))
      if (ImGui::Selectable(("recent: " + r).c_str())) app.path_input = r;
  }
  ImGui::EndChild();
  track(app, "file_list");
}

// Open / Save / Replace and Cancel; saving over an existing file takes a second, deliberate press.
void dialog_buttons(AppState& app, PathAction action, bool enter) {
  const bool save = action == PathAction::kSave;
  std::error_code ec;
  bool go = enter;
  const bool replaces = save && fs::is_regular_file(app.path_input, ec);
  if (replaces) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(170, 20, 20, 255));
    ImGui::TextWrapped("%s exists. %s", fs::path(app.path_input).filename().string().c_str(),
                       app.replace_armed == app.path_input
                           ? "Press Replace (or Enter) again to overwrite it."
                           : "Replace overwrites it after a second press.");
    ImGui::PopStyleColor();
  }
  const char* go_label = save ? (replaces ? "Replace##dlg" : "Save##dlg")
                         : action == PathAction::kCompare ? "Compare##dlg" : "Open##dlg";
  if (ui::button(app, go_label, ImVec2(120 * app.ui_scale, 0)))
    go = true;
  if (go && replaces && app.replace_armed != app.path_input) {
    app.replace_armed = app.path_input;
    go = false;
  }
  ImGui::SameLine();
  if (ui::button(app, "Cancel##dlg", ImVec2(120 * app.ui_scale, 0)) ||
      ImGui::IsKeyPressed(keys::kEscape, false))
    ImGui::CloseCurrentPopup();
  if (!go) return;
  ImGui::CloseCurrentPopup();
  const std::string p = app.path_input;
  if (save) save_file(app, p);
  else take_file(app, action, p);
}

void path_dialog(AppState& app, const char* title, PathAction action) {
  ImGui::SetNextWindowSize(ImVec2(640 * app.ui_scale, 0), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal(title, nullptr,
                              ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize))
    return;
  app.active_modal = title;
  ImGui::TextUnformatted("File (JSON scenario):");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool enter = ImGui::InputText("##path", &app.path_input, ImGuiInputTextFlags_EnterReturnsTrue);
  track(app, "Path");
  file_list(app, action);
  dialog_buttons(app, action, enter);
  ImGui::EndPopup();
}

void modals(AppState& app) {
  app.active_modal.clear();
  if (app.quit_requested) {
    app.quit_requested = false;
    if (app.doc.dirty) app.modal = Modal::kQuit;
    else app.quit_now = true;
  }
  static const char* kTitles[] = {"", "Error", "Open scenario", "Save scenario as",
                                  "Unsaved changes", "Recover unsaved work?", "Compare with scenario"};
  if (app.modal != Modal::kNone) {
    ImGui::OpenPopup(kTitles[static_cast<int>(app.modal)]);
    app.modal = Modal::kNone;
  }
  const ImVec2 centre(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f);
  const float bw = 170 * app.ui_scale;
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(620 * app.ui_scale, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    app.active_modal = "Error";
    ImGui::TextUnformatted(app.error_title.c_str());
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(170, 20, 20, 255));
    ImGui::TextWrapped("%s", app.error_text.c_str());
    ImGui::PopStyleColor();
    if (ui::button(app, "OK", ImVec2(bw, 0)) || ImGui::IsKeyPressed(keys::kEnter) ||
        ImGui::IsKeyPressed(keys::kEscape, false))
      ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  path_dialog(app, "Open scenario", PathAction::kOpen);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  path_dialog(app, "Save scenario as", PathAction::kSave);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  path_dialog(app, "Compare with scenario", PathAction::kCompare);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr,
                             ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
    app.active_modal = "Unsaved changes";
    ImGui::Text("%s has unsaved changes. Save them before quitting?", file_label(app).c_str());
    if (ui::button(app, "Save and quit", ImVec2(bw, 0))) {
      ImGui::CloseCurrentPopup();
      if (save_file(app, "")) app.quit_now = true;
    }
    ImGui::SameLine();
    if (ui::button(app, "Quit without saving", ImVec2(bw, 0))) {
      ImGui::CloseCurrentPopup();
      app.quit_now = true;
    }
    ImGui::SameLine();
    if (ui::button(app, "Cancel##quit", ImVec2(bw, 0))) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr,
                             ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings)) {
    app.active_modal = "Recover unsaved work?";
    const std::string of = app.autosave_of.empty() ? "an untitled scenario" : app.autosave_of;
    ImGui::Text("A Merge Studio editor did not exit cleanly. An autosave of %s from %s exists.", of.c_str(),
                app.autosave_time.c_str());
    if (ui::button(app, "Recover", ImVec2(bw, 0))) {
      ImGui::CloseCurrentPopup();
      recover_autosave(app);
    }
    ImGui::SameLine();
    if (ui::button(app, "Discard", ImVec2(bw, 0))) {
      ImGui::CloseCurrentPopup();
      discard_orphaned_autosave(app);
    }
    ImGui::EndPopup();
  }
}

void main_layout(AppState& app) {
  const ImGuiIO& io = ImGui::GetIO();
  menu(app);
  const float menu_h = ImGui::GetFrameHeight();
  const float status_h = ImGui::GetFrameHeightWithSpacing() + 8;
  ImGui::SetNextWindowPos(ImVec2(0, menu_h));
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, io.DisplaySize.y - menu_h - status_h));
  // No background of its own: every frame is first cleared to its colour (frame_clear_colour),
  // and on a software rasteriser a window-sized fill is about a third of a frame's pixels.
  ImGui::Begin("##main", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoBackground);
  {  // the border ImGui draws with the background
    const ImGuiStyle& st = ImGui::GetStyle();
    const ImVec2 p0 = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(p0, p1, false);
    if (st.WindowBorderSize > 0)
      dl->AddRect(p0, p1, ImGui::GetColorU32(ImGuiCol_Border), st.WindowRounding, 0, st.WindowBorderSize);
    dl->PopClipRect();
  }
  const float left_w = std::min(470.0f * app.ui_scale, io.DisplaySize.x * 0.4f);
  ImGui::BeginChild("##editor", ImVec2(left_w, 0), true);
  if (ImGui::BeginTabBar("##editor_tabs")) {
    static constexpr struct {
      const char* tab;
      const char* child;
      void (*panel)(AppState&);
    } kPanels[] = {{"Scenario", "##scn", ui::panel_scenario},
                   {"Speed limit", "##sl", ui::panel_speed_limit},
                   {"Planner", "##pl", ui::panel_planner},
                   {"Traffic", "##tr", ui::panel_traffic},
                   {"Sweep", "##sw", ui::panel_sweep}};
    for (const auto& p : kPanels) {
      const bool open = ImGui::BeginTabItem(p.tab);
      track(app, std::string("tab:") + p.tab);
      if (!open) continue;
      ImGui::BeginChild(p.child);
      p.panel(app);
      ImGui::EndChild();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("##views", ImVec2(0, 0), false);
  const float avail_h = ImGui::GetContentRegionAvail().y;
  const float bar_h = ImGui::GetFrameHeightWithSpacing() + 4;
  // The bird's-eye view: 30 % of the height, and at least what its overlays, lanes, signs and
  // ruler need at this UI scale (they all grow with it).
  const float bird_h = std::max(kBirdseyeMinHeightPx * app.ui_scale, avail_h * 0.30f);
  ImGui::BeginChild("##figs", ImVec2(0, avail_h - bird_h - bar_h - 8), false);
  ui::outcome_banner(app);
  ui::view_figures(app);
  ImGui::EndChild();
  ui::view_birdseye(app, ImVec2(ImGui::GetContentRegionAvail().x, bird_h), false);
  ui::playback_bar(app);
  ImGui::EndChild();
  ImGui::End();
  status_bar(app, io.DisplaySize.y - status_h, status_h);
}

}  // namespace

void draw_ui(AppState& app) {
  ++app.frame;
  begin_frame(app);
  shortcuts(app);
  if (app.presentation || app.exp.active) ui::draw_presentation(app);
  else main_layout(app);
  modals(app);
  if (app.exp.active) {
    if (app.exp.frame >= 0) app.play.t_s = app.exp.frame / app.exp.fps;
  } else {
    ui::advance_playback(app);
  }
  maybe_autosave(app);
  commit_edits(app, ImGui::IsAnyItemActive());
}

ImVec4 frame_clear_colour() {
  ImVec4 c = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  c.w = 1.0f;
  return c;
}

void after_render(AppState& app) {
  write_figure_png(app);
  ExportJob& e = app.exp;
  if (!e.active) return;
  if (e.frames == 0) {
    const int n = static_cast<int>(std::floor(ui::play_end(app) * e.fps)) + 1;
    e.frames = e.max_frames > 0 ? std::min(n, e.max_frames) : n;
    std::error_code ec;
    fs::create_directories(e.dir, ec);
    if (ec || ui::figures(app) == nullptr) {
      e.active = false;
      e.status = "Export failed: " + (ec ? ec.message() : std::string("no plan"));
      return;
    }
  }
  if (e.frame >= 0 && app.capture) {
    const render::Image img = app.capture();
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05d.png", e.frame);
    std::string err;
    if (!render::write_png(img, (fs::path(e.dir) / name).string(), &err)) {
      e.active = false;
      e.status = "Export failed: " + err;
      return;
    }
  }
  ++e.frame;
  e.status = "Exporting frame " + std::to_string(std::max(e.frame, 0)) + " / " + std::to_string(e.frames);
  if (e.frame >= e.frames) {
    e.active = false;
    e.status = "Exported " + std::to_string(e.frames) + " frames to " + e.dir;
    app.play.t_s = e.resume_t_s;
    if (e.mp4 && ffmpeg_available()) {
      if (app.ffmpeg.joinable()) app.ffmpeg.join();
      const std::string cmd = "ffmpeg -y -loglevel error -framerate " + std::to_string(static_cast<int>(e.fps)) +
                              " -i " + shell_quote((fs::path(e.dir) / "frame_%05d.png").string()) +
                              " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " +
                              shell_quote((fs::path(e.dir) / "playback.mp4").string()) + " >/dev/null 2>&1";
      e.status += " (encoding playback.mp4...)";
      app.mp4_state = 1;
      std::atomic<int>* st = &app.mp4_state;
      app.ffmpeg = std::thread([cmd, st] { st->store(std::system(cmd.c_str()) == 0 ? 2 : 3); });
    } else if (e.mp4) {
      e.status += " (ffmpeg not installed: no MP4)";
    }
  }
}

}  // namespace merge::gui
