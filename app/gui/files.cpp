// Open, save (atomic), recent files, autosave and crash recovery.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <algorithm>

#include "app_state.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/scenario_layout.hpp"

namespace fs = std::filesystem;

namespace merge::gui {

namespace {
constexpr std::size_t kMaxRecent = 8;

std::string autosave_path(const AppState& app) { return app.state_dir + "/autosave.json"; }
std::string autosave_meta_path(const AppState& app) { return app.state_dir + "/autosave.path"; }
std::string clean_exit_path(const AppState& app) { return app.state_dir + "/clean-exit"; }
std::string recent_path(const AppState& app) { return app.state_dir + "/recent.txt"; }

void ensure_state_dir(const AppState& app) {
  std::error_code ec;
  if (!app.state_dir.empty()) fs::create_directories(app.state_dir, ec);
}

void save_recent(const AppState& app) {
  ensure_state_dir(app);
  std::string text;
  for (const auto& r : app.recent) text += r + "\n";
  std::string err;
  write_atomic(recent_path(app), text, &err);
}

}  // namespace

void show_error(AppState& app, const std::string& title, const std::string& text) {
  app.error_title = title;
  app.error_text = text;
  app.modal = Modal::kError;
  app.status = title;
}

std::string default_state_dir() {
  if (const char* d = std::getenv("MERGE_STUDIO_STATE_DIR"); d != nullptr && *d != '\0')
    return d;
  if (const char* x = std::getenv("XDG_STATE_HOME"); x != nullptr && *x != '\0')
    return std::string(x) + "/merge-studio";
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0')
    return std::string(h) + "/.local/state/merge-studio";
  return "/tmp/merge-studio-state";
}

bool write_atomic(const std::string& path, const std::string& text, std::string* error,
                  const std::function<void(std::size_t)>& chunk) {
  auto fail = [&](const std::string& what) {
    if (error != nullptr) *error = what + ": " + std::strerror(errno);
    return false;
  };
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) return fail("cannot create a temporary file in " + dir.string());
  const std::string tmp(name.data());
  std::size_t off = 0;
  while (off < text.size()) {
    const std::size_t n = std::min<std::size_t>(text.size() - off, std::size_t{1} << 20);
    const ssize_t w = ::write(fd, text.data() + off, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      const bool r = fail("cannot write " + tmp);
      ::close(fd);
      ::unlink(tmp.c_str());
      return r;
    }
    off += static_cast<std::size_t>(w);
    if (chunk) chunk(off);
  }
  if (::fsync(fd) != 0) {
    const bool r = fail("cannot fsync " + tmp);
    ::close(fd);
    ::unlink(tmp.c_str());
    return r;
  }
  ::fchmod(fd, 0644);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const bool r = fail("cannot rename " + tmp + " to " + path);
    ::unlink(tmp.c_str());
    return r;
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

bool open_file(AppState& app, const std::string& path) {
  try {
    scenario::Scenario s = scenario::load_scenario(path);
    std::error_code ec;
    const std::string abs = fs::absolute(path, ec).lexically_normal().string();
    set_document(app, s, ec ? path : abs, false);
    add_recent(app, app.doc.path);
    app.status = "Opened " + path;
    return true;
  } catch (const scenario::ScenarioError& e) {
    show_error(app, "Cannot open the scenario", e.what());
  } catch (const std::exception& e) {
    show_error(app, "Cannot open the scenario", path + ": " + e.what());
  }
  return false;
}

namespace {
// The text whose layout a save keeps: the file being replaced, else the open document's file;
// "" when neither is a readable scenario-sized file.
std::string layout_source(const AppState& app, const std::string& target) {
  for (const std::string& p : {target, app.doc.path}) {
    std::error_code ec;
    if (p.empty() || !fs::is_regular_file(p, ec) ||
        fs::file_size(p, ec) > scenario::kMaxScenarioFileBytes)
      continue;
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  return "";
}
}  // namespace

bool save_file(AppState& app, const std::string& path_in) {
  const std::string path = path_in.empty() ? app.doc.path : path_in;
  if (path.empty()) {
    app.path_input = "scenario.json";
    app.modal = Modal::kSaveAs;
    return false;
  }
  if (!app.validation_error.empty()) {
    show_error(app, "Cannot save an invalid scenario", app.validation_error);
    return false;
  }
  std::string err;
  // In the layout of the file it replaces (or of the open file): the smallest diff.
  const std::string text = scenario::scenario_text_like(app.doc.scenario, layout_source(app, path));
  if (!write_atomic(path, text, &err)) {
    show_error(app, "Cannot save the scenario", err);
    return false;
  }
  std::error_code ec;
  app.doc.path = fs::absolute(path, ec).lexically_normal().string();
  app.doc.saved = app.doc.scenario;
  app.doc.dirty = false;
  add_recent(app, app.doc.path);
  discard_autosave(app);
  app.status = "Saved " + path;
  return true;
}

void add_recent(AppState& app, const std::string& path) {
  auto& r = app.recent;
  r.erase(std::remove(r.begin(), r.end(), path), r.end());
  r.insert(r.begin(), path);
  if (r.size() > kMaxRecent) r.resize(kMaxRecent);
  save_recent(app);
}

void save_preferences(AppState& app) {
  ensure_state_dir(app);
  std::string err;
  write_atomic(app.state_dir + "/speed_unit.txt", app.speeds_in_kmh ? "km/h\n" : "m/s\n", &err);
}

void load_state(AppState& app) {
  if (app.state_dir.empty()) app.state_dir = default_state_dir();
  {
    std::ifstream unit(app.state_dir + "/speed_unit.txt");
    std::string u;
    if (std::getline(unit, u)) app.speeds_in_kmh = u != "m/s";
  }
  app.recent.clear();
  std::ifstream in(recent_path(app));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && app.recent.size() < kMaxRecent) app.recent.push_back(line);
  // An autosave newer than the last clean exit: the previous session did not end cleanly.
  std::error_code ec;
  if (fs::is_regular_file(autosave_path(app), ec)) {
    const auto t_auto = fs::last_write_time(autosave_path(app), ec);
    std::error_code ec2;
    const bool has_clean = fs::exists(clean_exit_path(app), ec2);
    const bool newer = !has_clean || fs::last_write_time(clean_exit_path(app), ec2) <= t_auto;
    if (newer) {
      const auto sys = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
          t_auto - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
      const std::time_t tt = std::chrono::system_clock::to_time_t(sys);
      char buf[64];
      std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&tt));
      app.autosave_time = buf;
      std::ifstream m(autosave_meta_path(app));
      std::getline(m, app.autosave_of);
      app.modal = Modal::kRecover;
    }
  }
}

void maybe_autosave(AppState& app) {
  if (!app.doc.dirty && app.autosave_written) {  // undone back to the file: nothing to recover
    discard_autosave(app);
    app.autosaved_generation = 0;
  }
  if (!app.doc.dirty || app.autosaved_generation == app.generation) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - app.last_autosave).count() < app.autosave_interval_s)
    return;
  app.last_autosave = now;
  app.autosaved_generation = app.generation;
  ensure_state_dir(app);
  std::string err;
  // Written even when invalid (it is the user's work); recovery shows validation errors.
  const std::string text = scenario::scenario_to_json(app.doc.scenario).dump(2) + "\n";
  if (write_atomic(autosave_path(app), text, &err)) {
    write_atomic(autosave_meta_path(app), app.doc.path + "\n", &err);
    app.autosave_written = true;
  }
}

void recover_autosave(AppState& app) {
  const std::string orig = app.autosave_of;  // read with the autosave's time (load_state)
  try {
    std::ifstream in(autosave_path(app));
    std::stringstream ss;
    ss << in.rdbuf();
    const auto j = nlohmann::json::parse(ss.str());
    scenario::Scenario s = scenario::scenario_from_json(j, autosave_path(app));
    set_document(app, s, orig, true);
    app.status = "Recovered the autosave of " + app.autosave_time;
  } catch (const std::exception& e) {
    show_error(app, "Cannot recover the autosave", e.what());
  }
}

void discard_autosave(AppState& app) {
  app.autosave_written = false;
  std::error_code ec;
  fs::remove(autosave_path(app), ec);
  fs::remove(autosave_meta_path(app), ec);
}

void clean_exit(AppState& app) {
  discard_autosave(app);
  ensure_state_dir(app);
  std::string err;
  write_atomic(clean_exit_path(app), "clean exit\n", &err);
}

}  // namespace merge::gui
