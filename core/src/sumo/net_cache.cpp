#include "merge/sumo/net_cache.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>

#include "child_process.hpp"

namespace merge::sumo {

namespace fs = std::filesystem;

std::string content_hash(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  static const char* hex = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = hex[h & 15];
  return out;
}

fs::path default_cache_dir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "merge-studio" / "sumo";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "merge-studio" / "sumo";
  return fs::temp_directory_path() / "merge-studio-sumo";
}

std::string sumo_home() {
  if (const char* s = std::getenv("SUMO_HOME"); s && *s) return s;
  return "/usr/share/sumo";
}

namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

/// A new folder next to `final_dir` to fill before renaming it into place.
fs::path scratch_dir_for(const fs::path& final_dir) {
  std::random_device rd;
  for (int attempt = 0; attempt < 16; ++attempt) {
    std::string name = ".";  // appended piece by piece: GCC 12 warns falsely on "." + string
    name += final_dir.filename().string();
    name += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(rd());
    const fs::path p = final_dir.parent_path() / name;
    if (fs::create_directory(p)) return p;
  }
  throw std::runtime_error(final_dir.parent_path().string() + ": cannot create a folder");
}

/// Renames `scratch` to `final_dir`; if another process got there first, keeps theirs.
void publish(const fs::path& scratch, const fs::path& final_dir) {
  std::error_code ec;
  fs::rename(scratch, final_dir, ec);
  if (ec) {
    fs::remove_all(scratch);
    if (!fs::exists(final_dir)) throw std::runtime_error(final_dir.string() + ": " + ec.message());
  }
}

const std::vector<std::string> kNetconvertFlags = {
    "--no-turnarounds", "true", "--no-internal-links", "true", "--offset.disable-normalization",
    "true", "--precision", "6", "--no-warnings", "false"};

void run_netconvert(const fs::path& dir, const NetconvertOptions& o) {
  detail::SpawnSpec spec;
  spec.argv = {o.program, "-n", (dir / "road.nod.xml").string(), "-e", (dir / "road.edg.xml").string(),
               "-x", (dir / "road.con.xml").string(), "-o", (dir / "road.net.xml").string()};
  spec.argv.insert(spec.argv.end(), kNetconvertFlags.begin(), kNetconvertFlags.end());
  spec.set_env = {"SUMO_HOME=" + sumo_home()};
  spec.log_file = dir / "netconvert.log";
  const pid_t pid = detail::spawn(spec);
  auto st = detail::wait_for_exit(pid, o.timeout_s);
  if (!st) {
    detail::kill_and_reap(pid);
    throw std::runtime_error(o.program + " did not finish within " + std::to_string(o.timeout_s) +
                             " s and was stopped; its log: " + detail::file_tail(spec.log_file));
  }
  if (!st->exited || st->code != 0 || !fs::exists(dir / "road.net.xml"))
    throw std::runtime_error(o.program + " failed (" + st->describe() + "): " +
                             detail::file_tail(spec.log_file));
}

}  // namespace

BuiltNetwork build_network(const Network& n, const fs::path& cache_dir, const NetconvertOptions& o) {
  const PlainXml x = plain_xml(n);
  std::string key = x.nodes + x.edges + x.connections;
  for (const auto& f : kNetconvertFlags) key += " " + f;
  BuiltNetwork b;
  b.hash = content_hash(key);
  fs::create_directories(cache_dir);
  const fs::path final_dir = cache_dir / ("net-" + b.hash);
  b.net_file = final_dir / "road.net.xml";
  if (fs::exists(b.net_file)) {
    b.from_cache = true;
    return b;
  }
  const fs::path scratch = scratch_dir_for(final_dir);
  try {
    write_text(scratch / "road.nod.xml", x.nodes);
    write_text(scratch / "road.edg.xml", x.edges);
    write_text(scratch / "road.con.xml", x.connections);
    run_netconvert(scratch, o);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(scratch, ec);
    throw;
  }
  publish(scratch, final_dir);
  return b;
}

fs::path cache_text_file(const fs::path& cache_dir, const std::string& stem,
                         const std::string& extension, const std::string& text) {
  fs::create_directories(cache_dir);
  const fs::path path = cache_dir / (stem + "-" + content_hash(text) + extension);
  if (fs::exists(path)) return path;
  const fs::path scratch = scratch_dir_for(path);
  write_text(scratch / "file", text);
  std::error_code ec;
  fs::rename(scratch / "file", path, ec);
  fs::remove_all(scratch);
  if (ec && !fs::exists(path)) throw std::runtime_error(path.string() + ": " + ec.message());
  return path;
}

}  // namespace merge::sumo
