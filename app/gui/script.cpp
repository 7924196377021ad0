// The script runner (format: docs/gui.md).
#include "script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "keys.hpp"
#include "ui_internal.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace merge::gui {

namespace {

std::vector<std::string> tokenize(const std::string& line) {
  std::vector<std::string> t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size() || line[i] == '#') break;
    std::string cur;
    if (line[i] == '"') {
      ++i;
      while (i < line.size() && line[i] != '"') {
        if (line[i] == '\\' && i + 1 < line.size()) ++i;
        cur += line[i++];
      }
      ++i;
    } else {
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) cur += line[i++];
    }
    t.push_back(cur);
  }
  return t;
}

double to_num(const std::string& s) {
  std::size_t n = 0;
  const double v = std::stod(s, &n);
  if (n != s.size()) throw std::runtime_error("not a number: " + s);
  return v;
}

int key_code(const std::string& k) {
  static const std::pair<const char*, int> named[] = {
      {"space", keys::kSpace},   {"escape", keys::kEscape}, {"esc", keys::kEscape},
      {"enter", keys::kEnter},   {"return", keys::kEnter},  {"tab", keys::kTab},
      {"backspace", keys::kBackspace}, {"delete", keys::kDelete}, {"del", keys::kDelete},
      {"right", keys::kRight},   {"left", keys::kLeft},     {"down", keys::kDown},
      {"up", keys::kUp},         {"home", keys::kHome},     {"end", keys::kEnd},
      {"pageup", keys::kPageUp}, {"pagedown", keys::kPageDown}, {"f5", keys::kF5},
      {"f11", keys::kF11}};
  for (const auto& [n, c] : named)
    if (k == n) return c;
  if (k.size() == 1 && std::isalnum(static_cast<unsigned char>(k[0])))
    return std::toupper(static_cast<unsigned char>(k[0]));
  throw std::runtime_error("unknown key: " + k);
}

/// Compares a JSON value with the expected text: numbers (with tolerance), strings, booleans.
bool compare(const nlohmann::json& v, const std::string& op, const std::string& want, double tol,
             std::string* got) {
  *got = v.dump();
  if (v.is_number()) {
    const double a = v.get<double>(), b = to_num(want);
    if (op == "==" || op == "~") return std::abs(a - b) <= (op == "~" ? std::max(tol, 1e-6) : tol);
    if (op == "!=") return std::abs(a - b) > tol;
    if (op == "<") return a < b;
    if (op == ">") return a > b;
    if (op == "<=") return a <= b;
    if (op == ">=") return a >= b;
    throw std::runtime_error("unknown operator " + op);
  }
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (op == "==") return s == want;
  if (op == "!=") return s != want;
  if (op == "contains") return s.find(want) != std::string::npos;
  throw std::runtime_error("operator " + op + " needs a number, got " + v.dump());
}

// The share of its figure's width (or height) a figure's plot area takes, 0..1; null when the
// figure was not drawn.
nlohmann::json plot_share(const AppState& app, const std::string& name, bool width) {
  const auto plot = app.plots.find(name);
  const auto figure = app.items.find(name);
  if (plot == app.plots.end() || figure == app.items.end()) return nullptr;
  const render::AxisMap& p = plot->second;
  const auto& f = figure->second;
  const float whole = width ? f.max.x - f.min.x : f.max.y - f.min.y;
  if (!(whole > 0)) return nullptr;
  return (width ? p.max.x - p.min.x : p.max.y - p.min.y) / whole;
}

nlohmann::json state_value(const AppState& app, const std::string& key) {
  if (key == "dirty") return app.doc.dirty;
  if (key == "undo") return app.doc.undo.size();
  if (key == "redo") return app.doc.redo.size();
  if (key == "modal") return app.active_modal;
  if (key == "autosave_of") return app.autosave_of;
  if (key == "metric_names_clipped") return app.metric_names_clipped;
  if (key == "path") return app.doc.path;
  if (key == "vehicles") return app.doc.scenario.vehicles.size();
  if (key == "selected_vehicle") return app.selected_vehicle;
  if (key == "selected_point") return app.selected_point;
  if (key == "presentation") return app.presentation;
  if (key == "playing") return app.play.playing;
  if (key == "t") return app.play.t_s;
  if (key == "generation") return app.generation;
  if (key == "results") return app.results_accepted;
  if (key == "stale_dropped") return app.stale_dropped;
  if (key == "invalid") return !app.validation_error.empty();
  if (key == "validation_error") return app.validation_error;
  if (key == "error_field") return app.field_error.label;
  if (key == "path_input") return app.path_input;
  if (key == "hover") return app.hover_text;
  if (key == "pinned") return app.pin.active;
  if (key == "pinned_source") return app.pin.source;
  if (key == "sweep_points") return app.sweep ? app.sweep->points().size() : 0;
  if (key == "sweep_stale") return app.sweep_stale;
  if (key == "plan_ok") return app.result && app.result->ok;
  if (key == "plan_error") return app.result ? app.result->error : std::string();
  if (key == "idle") return plan_idle(app);
  if (key == "cancelled") return app.cancelled;
  if (key == "partial") return app.live.has_value();
  if (key == "preview") return app.live && app.live->preview;
  if (key == "live_updates") return app.live_updates;
  if (key == "stage") return app.progress.running ? app.progress.stage : std::string();
  if (key == "progress")  // [0, 1] closed-loop time reached / duration of the running job
    return app.progress.running && app.progress.duration_s > 0
               ? std::min(1.0, app.progress.t_s / app.progress.duration_s) : 0.0;
  if (key == "result_generation") return app.result ? app.result->generation : 0;
  if (key == "stale") return !ui::stale_badge(app).empty();
  if (key == "status") return app.status;
  if (key == "error") return app.error_text;
  if (key == "estimate_states") return app.estimate ? app.estimate->estimate.states : -1;
  if (key == "ui_scale") return app.ui_scale;
  if (key == "exporting") return app.exp.active;
  if (key == "export_frames") return app.exp.frames;
  if (key == "mp4") return app.mp4_state.load();
  if (key.rfind("banner:", 0) == 0) {  // a planner's line of the outcome banner, e.g. banner:DMDP
    const auto it = app.banner_text.find(key.substr(7));
    return it != app.banner_text.end() ? it->second : std::string();
  }
  if (key.rfind("plot_top:", 0) == 0) {  // [px] the top of a figure's plot area, e.g. plot_top:figure:position
    const auto it = app.plots.find(key.substr(9));
    return it != app.plots.end() ? nlohmann::json(it->second.min.y) : nlohmann::json();
  }
  if (key.rfind("plot_y_max:", 0) == 0) {  // the top of a figure's y axis, in its unit
    const auto it = app.plots.find(key.substr(11));
    return it != app.plots.end() ? nlohmann::json(it->second.y.hi) : nlohmann::json();
  }
  if (key.rfind("plot_width_share:", 0) == 0) return plot_share(app, key.substr(17), true);
  if (key.rfind("plot_height_share:", 0) == 0) return plot_share(app, key.substr(18), false);
  if (key == "vehicles_seen") {  // the other vehicles of the DMDP run (SUMO: its flows too)
    const auto* d = app.result ? &app.result->figures : nullptr;
    if (d == nullptr) return 0;
    return std::count_if(d->vehicles.begin(), d->vehicles.end(),
                         [](const render::VehicleTrack& v) { return v.run <= 0; });
  }
  if (key == "dmdp_merged") {
    const auto* d = app.result ? &app.result->figures : nullptr;
    return d != nullptr && !d->egos.empty() && d->egos[0].merged;
  }
  if (key == "dmdp_merge_t") {
    const auto* d = app.result ? &app.result->figures : nullptr;
    return d != nullptr && !d->egos.empty() ? d->egos[0].merge_t_s : -1.0;
  }
  throw std::runtime_error("unknown state key: " + key);
}

}  // namespace

bool ScriptRunner::load(const std::string& path, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error != nullptr) *error = "cannot read the script " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  load_text(ss.str(), path);
  return true;
}

int load_script_option(ScriptRunner& script, const std::string& path, AppState& app) {
  if (path.empty()) return 0;
  std::string err;
  if (script.load(path, &err)) return 0;
  std::cerr << "merge-studio: " << err << "\n";
  app.quit_now = true;
  return 2;
}

void ScriptRunner::load_text(const std::string& text, const std::string& name) {
  lines_.clear();
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) lines_.push_back(line);
  if (lines_.empty()) lines_.push_back("");
  name_ = name;
}

void ScriptRunner::fail(const std::string& m) {
  if (failed_) return;
  failed_ = true;
  done_ = true;
  error_ = name_ + ":" + std::to_string(line_no_) + ": " + m;
  std::cerr << "script: " << error_ << "\n";
  frames_.clear();
}

ImVec2 ScriptRunner::item_point(AppState& app, const std::string& name, float fx, float fy) {
  const auto it = app.items.find(name);
  if (it == app.items.end() || it->second.frame < app.frame - 1) {
    std::string known;
    int n = 0;
    for (const auto& [k, r] : app.items)
      if (r.frame >= app.frame - 1 && n++ < 60) known += " \"" + k + "\"";
    throw std::runtime_error("no visible item \"" + name + "\"; visible:" + known);
  }
  const auto& r = it->second;
  // The part of the item its panel shows: a user cannot click what is scrolled out of view.
  const ImVec2 lo(std::max(r.min.x, r.clip_min.x), std::max(r.min.y, r.clip_min.y));
  const ImVec2 hi(std::min(r.max.x, r.clip_max.x), std::min(r.max.y, r.clip_max.y));
  if (hi.x - lo.x < 1.0f || hi.y - lo.y < 1.0f)
    throw std::runtime_error("item \"" + name +
                             "\" is outside its panel's view (scroll_item the panel first)");
  const ImVec2 p(r.min.x + (r.max.x - r.min.x) * fx, r.min.y + (r.max.y - r.min.y) * fy);
  return ImVec2(std::clamp(p.x, lo.x, hi.x - 1.0f), std::clamp(p.y, lo.y, hi.y - 1.0f));
}

ImVec2 ScriptRunner::data_point(AppState& app, const std::string& plot, double x, double y) {
  const auto it = app.plots.find(plot);
  if (it == app.plots.end()) throw std::runtime_error("no plot \"" + plot + "\" drawn yet");
  return it->second.to_pixel(x, y);
}

void ScriptRunner::click_at(ImVec2 p, int button, int clicks) {
  Frame m;
  m.set_pos = true;
  m.pos = p;
  frames_.push_back(m);
  for (int i = 0; i < clicks; ++i) {
    Frame d;
    d.button = button;
    d.down = true;
    frames_.push_back(d);
    Frame u;
    u.button = button;
    u.down = false;
    frames_.push_back(u);
  }
  frames_.push_back(Frame{});
}

void ScriptRunner::drag(ImVec2 a, ImVec2 b, int n) {
  n = std::max(n, 2);
  Frame m;
  m.set_pos = true;
  m.pos = a;
  frames_.push_back(m);
  Frame d;
  d.button = 0;
  d.down = true;
  frames_.push_back(d);
  for (int i = 1; i <= n; ++i) {
    const float f = static_cast<float>(i) / static_cast<float>(n);
    Frame s;
    s.set_pos = true;
    s.pos = ImVec2(a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f);
    frames_.push_back(s);
  }
  Frame u;
  u.button = 0;
  u.down = false;
  frames_.push_back(u);
  frames_.push_back(Frame{});
}

// The script commands (docs/gui.md, "Scripts"): one function a command, looked up in a table
// with the number of arguments each needs.
struct ScriptCommands {
  using Tokens = std::vector<std::string>;
  using Frame = ScriptRunner::Frame;
  using Fn = void (*)(ScriptRunner&, AppState&, const Tokens&);
  struct Entry {
    const char* name;
    std::size_t min_args;
    Fn run;
  };
  static const std::vector<Entry>& table();

  static float arg_f(const Tokens& t, std::size_t i) { return static_cast<float>(to_num(t[i])); }
  static int arg_int_or(const Tokens& t, std::size_t i, int fallback) {
    return t.size() > i ? static_cast<int>(to_num(t[i])) : fallback;
  }
  static std::string joined(const Tokens& t) {
    std::string out;
    for (std::size_t i = 1; i < t.size(); ++i) out += (i > 1 ? " " : "") + t[i];
    return out;
  }
  // Mouse button and click count of click / dblclick / rclick (+ _item, _data).
  static int button_of(const std::string& c) { return c.rfind("rclick", 0) == 0 ? 1 : 0; }
  static int clicks_of(const std::string& c) { return c.rfind("dblclick", 0) == 0 ? 2 : 1; }
  static void hover(ScriptRunner& r, ImVec2 p) {
    Frame m;
    m.set_pos = true;
    m.pos = p;
    r.frames_.push_back(m);
  }
  // A wheel step at p, with the modifiers named in `mods` ("ctrl", "shift+ctrl", "" none) held.
  static void wheel(ScriptRunner& r, ImVec2 p, float amount, const std::string& mods) {
    hover(r, p);
    Frame w;
    w.wheel = amount;
    w.ctrl = mods.find("ctrl") != std::string::npos;
    w.shift = mods.find("shift") != std::string::npos;
    w.alt = mods.find("alt") != std::string::npos;
    r.frames_.push_back(w);
    r.frames_.push_back(Frame{});
  }

  // ---- input ----
  static void move(ScriptRunner& r, AppState&, const Tokens& t) {
    hover(r, ImVec2(arg_f(t, 1), arg_f(t, 2)));
  }
  static void button(ScriptRunner& r, AppState&, const Tokens& t) {
    Frame m;
    m.button = arg_int_or(t, 1, 0);
    m.down = t[0] == "down";
    r.frames_.push_back(m);
  }
  static void click(ScriptRunner& r, AppState&, const Tokens& t) {
    r.click_at(ImVec2(arg_f(t, 1), arg_f(t, 2)), button_of(t[0]), clicks_of(t[0]));
  }
  static void click_item(ScriptRunner& r, AppState& app, const Tokens& t) {
    const float fx = t.size() > 3 ? arg_f(t, 2) : 0.5f, fy = t.size() > 3 ? arg_f(t, 3) : 0.5f;
    r.click_at(r.item_point(app, t[1], fx, fy), button_of(t[0]), clicks_of(t[0]));
  }
  static void hover_item(ScriptRunner& r, AppState& app, const Tokens& t) {
    hover(r, r.item_point(app, t[1], t.size() > 3 ? arg_f(t, 2) : 0.5f,
                          t.size() > 3 ? arg_f(t, 3) : 0.5f));
    r.frames_.push_back(Frame{});
  }
  static void hover_data(ScriptRunner& r, AppState& app, const Tokens& t) {
    hover(r, r.data_point(app, t[1], to_num(t[2]), to_num(t[3])));
    r.frames_.push_back(Frame{});
  }
  static void click_data(ScriptRunner& r, AppState& app, const Tokens& t) {
    r.click_at(r.data_point(app, t[1], to_num(t[2]), to_num(t[3])), button_of(t[0]),
               clicks_of(t[0]));
  }
  static void drag(ScriptRunner& r, AppState&, const Tokens& t) {
    r.drag(ImVec2(arg_f(t, 1), arg_f(t, 2)), ImVec2(arg_f(t, 3), arg_f(t, 4)), arg_int_or(t, 5, 10));
  }
  static void drag_item(ScriptRunner& r, AppState& app, const Tokens& t) {
    const bool at = t.size() > 6;  // from the fraction FX, FY of the item (a slider's handle)
    const ImVec2 a = r.item_point(app, t[1], at ? arg_f(t, 5) : 0.5f, at ? arg_f(t, 6) : 0.5f);
    r.drag(a, ImVec2(a.x + arg_f(t, 2), a.y + arg_f(t, 3)), arg_int_or(t, 4, 10));
  }
  static void drag_data(ScriptRunner& r, AppState& app, const Tokens& t) {
    r.drag(r.data_point(app, t[1], to_num(t[2]), to_num(t[3])),
           r.data_point(app, t[1], to_num(t[4]), to_num(t[5])), arg_int_or(t, 6, 10));
  }
  static void scroll(ScriptRunner& r, AppState&, const Tokens& t) {
    wheel(r, ImVec2(arg_f(t, 1), arg_f(t, 2)), arg_f(t, 3), t.size() > 4 ? t[4] : "");
  }
  static void scroll_item(ScriptRunner& r, AppState& app, const Tokens& t) {
    wheel(r, r.item_point(app, t[1]), arg_f(t, 2), t.size() > 3 ? t[3] : "");
  }
  static void key(ScriptRunner& r, AppState&, const Tokens& t) {
    Frame k;
    std::stringstream ss(t[1]);
    for (std::string part; std::getline(ss, part, '+');) {
      std::transform(part.begin(), part.end(), part.begin(), ::tolower);
      if (part == "ctrl") k.ctrl = true;
      else if (part == "shift") k.shift = true;
      else if (part == "alt") k.alt = true;
      else k.keys.push_back(key_code(part));
    }
    r.frames_.push_back(k);
    r.frames_.push_back(Frame{});
  }
  static void type(ScriptRunner& r, AppState&, const Tokens& t) {
    Frame k;
    k.text = joined(t);
    r.frames_.push_back(k);
    r.frames_.push_back(Frame{});
  }

  // ---- time ----
  static void wait(ScriptRunner& r, AppState&, const Tokens& t) {
    for (int i = 0, n = arg_int_or(t, 1, 1); i < n; ++i) r.frames_.push_back(Frame{});
  }
  static void sleep(ScriptRunner& r, AppState&, const Tokens& t) {
    const double until = steady_now_s() + to_num(t[1]);
    Frame w;
    w.until = [until](AppState&) { return steady_now_s() >= until; };
    w.timeout_s = to_num(t[1]) + 60;
    w.what = "sleep";
    r.frames_.push_back(w);
  }
  // Wall-clock time in which the script leaves the keyboard and mouse to the platform: a test
  // drives the window with real input (xdotool under Xvfb) meanwhile.
  static void real_input(ScriptRunner& r, AppState& app, const Tokens& t) {
    sleep(r, app, t);
    r.frames_.back().what = "real_input";
    r.frames_.back().platform_input = true;
  }
  static void wait_until(ScriptRunner& r, AppState&, const Tokens& t) {
    Frame w;
    if (t[0] == "wait_idle")  // the plans and a sweep, if one runs
      w.until = [](AppState& a) { return plan_idle(a) && (!a.sweep || a.sweep->done()); };
    else
      w.until = [](AppState& a) { return !a.exp.active && a.mp4_state.load() != 1; };
    w.timeout_s = t.size() > 1 ? to_num(t[1]) : 120;
    w.what = t[0];
    r.frames_.push_back(w);
    r.frames_.push_back(Frame{});
    r.frames_.push_back(Frame{});
  }
  static void screenshot(ScriptRunner& r, AppState&, const Tokens& t) {
    r.frames_.push_back(Frame{});
    Frame s;
    s.screenshot = t[1];
    r.frames_.push_back(s);
  }

  // ---- the document ----
  static void open(ScriptRunner&, AppState& app, const Tokens& t) { open_file(app, t[1]); }
  static void compare_file(ScriptRunner&, AppState& app, const Tokens& t) { compare_with_file(app, t[1]); }
  static void save(ScriptRunner&, AppState& app, const Tokens& t) {
    save_file(app, t.size() > 1 ? t[1] : "");
  }
  static void new_doc(ScriptRunner&, AppState& app, const Tokens&) {
    set_document(app, default_scenario(), "", false);
  }
  static void cancel(ScriptRunner&, AppState& app, const Tokens&) { cancel_plan(app); }
  static void mark(ScriptRunner&, AppState& app, const Tokens& t) {
    app.script_mark = t.size() > 1 ? t[1] : "";
  }
  static void undo_cmd(ScriptRunner&, AppState& app, const Tokens&) { undo(app); }
  static void redo_cmd(ScriptRunner&, AppState& app, const Tokens&) { redo(app); }
  static void set(ScriptRunner&, AppState& app, const Tokens& t) {
    nlohmann::json j = scenario::scenario_to_json(app.doc.scenario);
    nlohmann::json v;
    try {
      v = nlohmann::json::parse(t[2]);
    } catch (const std::exception&) {
      v = t[2];
    }
    j[nlohmann::json::json_pointer(t[1])] = v;
    const scenario::Scenario s = scenario::scenario_from_json(j, "set");
    apply_edit(app, [&](scenario::Scenario& x) { x = s; });
  }

  // ---- views, playback, export, quit ----
  static void presentation(ScriptRunner&, AppState& app, const Tokens& t) {
    app.presentation = t.size() < 2 || t[1] == "on";
    app.want_fullscreen = app.presentation;
  }
  static void play(ScriptRunner&, AppState& app, const Tokens& t) {
    app.play.playing = t[0] == "play";
  }
  static void seek(ScriptRunner&, AppState& app, const Tokens& t) { app.play.t_s = to_num(t[1]); }
  static void ui_scale(ScriptRunner&, AppState& app, const Tokens& t) {
    app.ui_scale = arg_f(t, 1);
    app.fonts_dirty = true;
  }
  static void export_frames(ScriptRunner&, AppState& app, const Tokens& t) {
    app.exp = ExportJob{};
    app.exp.resume_t_s = app.play.t_s;
    app.exp.dir = t[1];
    app.exp.fps = t.size() > 2 ? to_num(t[2]) : 20;
    app.exp.max_frames = arg_int_or(t, 3, 0);
    app.exp.mp4 = !(t.size() > 4 && t[4] == "nomp4");
    app.exp.active = true;
    app.exp.frame = -2;
  }
  static void quit(ScriptRunner& r, AppState& app, const Tokens& t) {
    if (t.size() > 1 && t[1] == "force") app.quit_now = true;
    else app.quit_requested = true;
    r.frames_.push_back(Frame{});
  }
  static void echo(ScriptRunner&, AppState&, const Tokens& t) {
    std::cout << "script: " << joined(t) << "\n";
  }

  // ---- checks ----
  static void assert_json(ScriptRunner&, AppState& app, const Tokens& t) {
    const bool file = t[0] == "assert_file";
    const std::size_t o = file ? 1 : 0;
    nlohmann::json j;
    if (file) {
      std::ifstream in(t[1]);
      if (!in) throw std::runtime_error("assert_file: cannot read " + t[1]);
      j = nlohmann::json::parse(in);
    } else {
      j = scenario::scenario_to_json(app.doc.scenario);
    }
    const nlohmann::json::json_pointer ptr(t[1 + o]);
    if (!j.contains(ptr)) throw std::runtime_error("assert: no " + t[1 + o]);
    std::string got;
    const double tol = t.size() > 4 + o ? to_num(t[4 + o]) : 1e-9;
    if (!compare(j[ptr], t[2 + o], t[3 + o], tol, &got))
      throw std::runtime_error("assert failed: " + t[1 + o] + " " + t[2 + o] + " " + t[3 + o] +
                               " (got " + got + ")");
  }
  static void assert_count(ScriptRunner&, AppState& app, const Tokens& t) {
    const nlohmann::json j = scenario::scenario_to_json(app.doc.scenario);
    const nlohmann::json::json_pointer ptr(t[1]);
    if (!j.contains(ptr)) throw std::runtime_error("assert_count: no " + t[1]);
    if (j[ptr].size() != static_cast<std::size_t>(to_num(t[2])))
      throw std::runtime_error("assert_count failed: " + t[1] + " has " +
                               std::to_string(j[ptr].size()) + ", want " + t[2]);
  }
  static void assert_state(ScriptRunner&, AppState& app, const Tokens& t) {
    std::string got;
    const double tol = t.size() > 4 ? to_num(t[4]) : 1e-9;
    if (!compare(state_value(app, t[1]), t[2], t[3], tol, &got))
      throw std::runtime_error("assert_state failed: " + t[1] + " " + t[2] + " " + t[3] +
                               " (got " + got + ")");
  }
  static void assert_item(ScriptRunner& r, AppState& app, const Tokens& t) {
    r.item_point(app, t[1]);
  }
};

const std::vector<ScriptCommands::Entry>& ScriptCommands::table() {
  static const std::vector<Entry> kTable = {
      {"move", 2, move},           {"down", 0, button},          {"up", 0, button},
      {"click", 2, click},         {"dblclick", 2, click},       {"rclick", 2, click},
      {"click_item", 1, click_item}, {"dblclick_item", 1, click_item},
      {"rclick_item", 1, click_item}, {"hover_item", 1, hover_item},
      {"click_data", 3, click_data}, {"dblclick_data", 3, click_data},
      {"rclick_data", 3, click_data}, {"hover_data", 3, hover_data},
      {"drag", 4, drag},           {"drag_item", 3, drag_item},
      {"drag_data", 5, drag_data}, {"scroll", 3, scroll},        {"scroll_item", 2, scroll_item},
      {"key", 1, key},             {"type", 1, type},            {"wait", 0, wait},
      {"sleep", 1, sleep},         {"real_input", 1, real_input}, {"wait_idle", 0, wait_until}, {"wait_export", 0, wait_until},
      {"screenshot", 1, screenshot}, {"open", 1, open},          {"save", 0, save},
      {"compare", 1, compare_file},
      {"new", 0, new_doc},         {"undo", 0, undo_cmd},        {"redo", 0, redo_cmd},
      {"set", 2, set},             {"presentation", 0, presentation}, {"play", 0, play},
      {"pause", 0, play},          {"seek", 1, seek},            {"ui_scale", 1, ui_scale},
      {"export", 1, export_frames}, {"quit", 0, quit},           {"echo", 0, echo},
      {"assert_model", 3, assert_json}, {"assert_file", 4, assert_json},
      {"assert_count", 2, assert_count}, {"assert_state", 3, assert_state},
      {"assert_item", 1, assert_item}, {"cancel", 0, cancel},   {"mark", 0, mark}};
  return kTable;
}

void ScriptRunner::run_command(AppState& app, const std::vector<std::string>& t) {
  const std::string& c = t[0];
  for (const auto& e : ScriptCommands::table()) {
    if (c != e.name) continue;
    if (t.size() < e.min_args + 1)
      throw std::runtime_error(c + " needs " + std::to_string(e.min_args) + " argument(s)");
    e.run(*this, app, t);
    return;
  }
  throw std::runtime_error("unknown command: " + c);
}

void ScriptRunner::before_frame(AppState& app, ImGuiIO& io) {
  waiting_ = false;
  if (!has_current_) {
    try {
      while (frames_.empty() && next_ < lines_.size() && !failed_) {
        line_no_ = static_cast<int>(next_) + 1;
        const auto t = tokenize(lines_[next_++]);
        if (!t.empty()) run_command(app, t);
      }
    } catch (const std::exception& e) {
      fail(e.what());
    }
    if (frames_.empty()) {
      if (next_ >= lines_.size()) done_ = true;
    } else {
      current_ = std::move(frames_.front());
      frames_.pop_front();
      has_current_ = true;
      wait_started_ = steady_now_s();
    }
  }
  // Keys of the previous frame are released.
  for (int k : held_keys_) io.KeysDown[k] = false;
  held_keys_.clear();
  if (has_current_ && current_.platform_input) {
    waiting_ = true;
    return;
  }
  io.KeyCtrl = io.KeyShift = io.KeyAlt = false;
  io.KeysDown[keys::kLeftControl] = io.KeysDown[keys::kLeftShift] = io.KeysDown[keys::kLeftAlt] = false;
  if (has_current_) {
    const Frame& f = current_;
    if (f.set_pos) mouse_ = f.pos;
    if (f.button >= 0 && f.button < 3) mouse_down_[f.button] = f.down;
    io.MouseWheel = f.wheel;
    for (int k : f.keys) {
      io.KeysDown[k] = true;
      held_keys_.push_back(k);
    }
    io.KeyCtrl = f.ctrl;
    io.KeyShift = f.shift;
    io.KeyAlt = f.alt;
    io.KeysDown[keys::kLeftControl] = f.ctrl;
    io.KeysDown[keys::kLeftShift] = f.shift;
    io.KeysDown[keys::kLeftAlt] = f.alt;
    for (char ch : f.text) io.AddInputCharacter(static_cast<unsigned char>(ch));
    if (f.until) waiting_ = true;
  }
  io.MousePos = mouse_;
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = mouse_down_[b];
}

void ScriptRunner::after_frame(AppState& app) {
  if (!has_current_) return;
  Frame& f = current_;
  if (!f.screenshot.empty()) {
    if (!app.capture) {
      fail("screenshot: no capture on this platform");
    } else {
      std::string err;
      if (!render::write_png(app.capture(), f.screenshot, &err)) fail("screenshot: " + err);
    }
  }
  if (f.until && !f.until(app)) {
    if (steady_now_s() - wait_started_ > f.timeout_s) {
      has_current_ = false;
      fail(f.what + ": timed out after " + std::to_string(f.timeout_s) + " s");
    }
    // Repeat this frame (no input changes).
    f.set_pos = false;
    f.button = -1;
    f.wheel = 0;
    f.keys.clear();
    f.text.clear();
    return;
  }
  has_current_ = false;
  if (frames_.empty() && next_ >= lines_.size()) done_ = true;
}

}  // namespace merge::gui
