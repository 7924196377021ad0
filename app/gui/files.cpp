// Open, save (atomic), recent files, autosave and crash recovery.
#include <fcntl.h>
#include <sys/file.h>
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
#include <thread>
#include <vector>
#include <algorithm>

#include "app_state.hpp"
#include "merge/scenario/scenario_io.hpp"
#include "merge/scenario/scenario_layout.hpp"

namespace fs = std::filesystem;

namespace merge::gui {

namespace {
constexpr std::size_t kMaxRecent = 8;

// Each running editor autosaves to files of its own, autosave-<pid>-<start time, us>.json and
// .path, and holds an flock on autosave-<pid>-<time>.lock for as long as it runs (the system
// releases it when the process ends, a crash included). So no two editors write the same
// autosave, and one whose lock nobody holds was left by an editor that crashed: the only kind
// offered; the editor offering it holds its lock until Recover or Discard, so that an editor
// started meanwhile does not offer it too. (autosave.json, of earlier versions, has no lock.)
std::string own_autosave_base(AppState& app) {
  if (app.autosave_name.empty()) {
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
    app.autosave_name = "autosave-" + std::to_string(static_cast<long>(getpid())) + "-" + std::to_string(us);
  }
  return app.state_dir + "/" + app.autosave_name;
}
std::string recent_path(const AppState& app) { return app.state_dir + "/recent.txt"; }

// The lock of the autosave at `base`, taken: its descriptor, or -1 where it cannot be taken (a
// running editor holds it; any other failure counts as that too: it proves nothing).
int try_lock(const std::string& base) {
  const int fd = ::open((base + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Takes this editor's lock (held by app.instance_lock until the state goes). Only a prober
// holds it otherwise, for microseconds: a few tries.
void take_instance_lock(AppState& app) {
  if (app.instance_lock.fd >= 0) return;
  const std::string base = own_autosave_base(app);
  for (int i = 0; i < 20 && app.instance_lock.fd < 0; ++i) {
    app.instance_lock.fd = try_lock(base);
    if (app.instance_lock.fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool is_autosave(const fs::path& p, const char* ext) {
  const std::string name = p.filename().string();
  return p.extension() == ext && (name.rfind("autosave-", 0) == 0 || name == std::string("autosave") + ext);
}

// The newest autosave that a crashed editor left ("" if none: its path without ".json"), with
// its lock taken into `claim`.
std::string orphaned_autosave(AppState& app, fs::file_time_type* when, FileLock* claim) {
  std::string best;
  std::error_code ec;
  const std::string own = own_autosave_base(app);
  for (const auto& e : fs::directory_iterator(app.state_dir, ec)) {
    if (!is_autosave(e.path(), ".json")) continue;
    const std::string base = (e.path().parent_path() / e.path().stem()).string();
    std::error_code ec2;
    const auto t = fs::last_write_time(e.path(), ec2);
    if (base == own || ec2 || (!best.empty() && t <= *when)) continue;
    const int fd = try_lock(base);
    if (fd < 0) continue;  // its editor runs
    claim->reset(fd);
    best = base;
    *when = t;
  }
  return best;
}

// Lock files that crashed editors with nothing to autosave left behind, an hour old or more
// (a newer one may be an editor's that is starting).
void remove_stale_locks(AppState& app) {
  std::error_code ec;
  const std::string own = own_autosave_base(app);
  const auto hour_ago = fs::file_time_type::clock::now() - std::chrono::hours(1);
  for (const auto& e : fs::directory_iterator(app.state_dir, ec)) {
    if (!is_autosave(e.path(), ".lock")) continue;
    const std::string base = (e.path().parent_path() / e.path().stem()).string();
    std::error_code ec2;
    if (base == own || fs::exists(base + ".json", ec2) || fs::last_write_time(e.path(), ec2) > hour_ago)
      continue;
    FileLock held;
    held.reset(try_lock(base));
    if (held.fd >= 0) fs::remove(e.path(), ec2);
  }
}

void remove_autosave_files(const std::string& base) {
  std::error_code ec;
  for (const char* ext : {".json", ".path", ".lock"}) fs::remove(base + ext, ec);
}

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

// This editor's autosave of the document, now: its path file, then the scenario.
bool write_autosave(AppState& app) {
  ensure_state_dir(app);
  std::string err;
  // Written even when invalid (it is the user's work); recovery shows validation errors.
  const std::string text = scenario::scenario_to_json(app.doc.scenario).dump(2) + "\n";
  const std::string base = own_autosave_base(app);
  if (!write_atomic(base + ".path", app.doc.path + "\n", &err) || !write_atomic(base + ".json", text, &err))
    return false;
  app.autosave_written = true;
  return true;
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
  // An autosave of an editor that is no longer running: it did not end cleanly.
  ensure_state_dir(app);
  take_instance_lock(app);
  remove_stale_locks(app);
  fs::file_time_type t_auto;
  app.orphan_autosave = orphaned_autosave(app, &t_auto, &app.orphan_lock);
  if (!app.orphan_autosave.empty()) {
    const auto sys = std::chrono::time_point_cast<std::chrono::system_clock::duration>(
        t_auto - fs::file_time_type::clock::now() + std::chrono::system_clock::now());
    const std::time_t tt = std::chrono::system_clock::to_time_t(sys);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::localtime(&tt));
    app.autosave_time = buf;
    std::ifstream m(app.orphan_autosave + ".path");
    std::getline(m, app.autosave_of);
    app.modal = Modal::kRecover;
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
  write_autosave(app);
}

void recover_autosave(AppState& app) {
  const std::string orig = app.autosave_of;  // read with the autosave's time (load_state)
  const std::string from = app.orphan_autosave + ".json";
  try {
    std::ifstream in(from);
    std::stringstream ss;
    ss << in.rdbuf();
    const auto j = nlohmann::json::parse(ss.str());
    scenario::Scenario s = scenario::scenario_from_json(j, from);
    set_document(app, s, orig, true);
    // The work becomes this editor's autosave: its path file, then the file itself moved (one
    // rename: a crash leaves it under one name or the other), then the crashed editor's rest.
    const std::string own = own_autosave_base(app);
    std::string err;
    std::error_code ec;
    const bool moved = write_atomic(own + ".path", orig + "\n", &err) && (fs::rename(from, own + ".json", ec), !ec);
    if (moved) app.autosave_written = true;
    if (moved || write_autosave(app)) remove_autosave_files(app.orphan_autosave);
    app.orphan_autosave.clear();
    app.orphan_lock.reset(-1);
    app.status = "Recovered the autosave of " + app.autosave_time;
  } catch (const std::exception& e) {
    show_error(app, "Cannot recover the autosave", e.what());
  }
}

void discard_orphaned_autosave(AppState& app) {
  if (!app.orphan_autosave.empty()) remove_autosave_files(app.orphan_autosave);
  app.orphan_autosave.clear();
  app.orphan_lock.reset(-1);
}

void discard_autosave(AppState& app) {
  app.autosave_written = false;
  std::error_code ec;
  const std::string base = own_autosave_base(app);
  fs::remove(base + ".json", ec);
  fs::remove(base + ".path", ec);
}

void clean_exit(AppState& app) {
  discard_autosave(app);
  if (app.instance_lock.fd < 0) return;
  std::error_code ec;
  fs::remove(own_autosave_base(app) + ".lock", ec);
  app.instance_lock.reset(-1);
}

void exit_keeping_work(AppState& app) {
  if (!app.doc.dirty) {
    clean_exit(app);
    return;
  }
  write_autosave(app);
  app.instance_lock.reset(-1);  // unheld: the next editor offers the autosave
}

void FileLock::reset(int new_fd) {
  if (fd >= 0) ::close(fd);
  fd = new_fd;
}

FileLock::~FileLock() { reset(-1); }

}  // namespace merge::gui
