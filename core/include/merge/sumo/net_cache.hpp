#pragma once
// Generated SUMO files, cached by content: the network (plain XML -> netconvert -> .net.xml) and
// the route files. A file's name carries the hash of everything it is made from, so a cached
// file is reused only for the same inputs; cached files are never edited.
#include <filesystem>
#include <string>
#include <string_view>

#include "merge/sumo/road_network.hpp"

namespace merge::sumo {

/// 64-bit FNV-1a of the bytes, as 16 hex digits (stable across platforms and runs).
std::string content_hash(std::string_view bytes);

/// $XDG_CACHE_HOME/merge-studio/sumo, else $HOME/.cache/merge-studio/sumo, else
/// <temp>/merge-studio-sumo.
std::filesystem::path default_cache_dir();

/// SUMO_HOME for the SUMO programs: $SUMO_HOME when set, else /usr/share/sumo (Debian's).
std::string sumo_home();

struct NetconvertOptions {
  std::string program = "netconvert";  // looked up on PATH
  double timeout_s = 60.0;             // [s] it is stopped and an error raised after this
};

struct BuiltNetwork {
  std::filesystem::path net_file;  // <cache>/net-<hash>/road.net.xml
  std::string hash;                // of the plain XML and netconvert's options
  bool from_cache = false;         // true: an earlier run made it
};

/// The network's .net.xml, converted now or found in `cache_dir` (created if needed). The plain
/// XML inputs and netconvert's log stay beside it. Concurrent callers are safe (each converts in
/// its own folder and renames it into place). Throws std::runtime_error naming the program, the
/// reason and the end of its log.
BuiltNetwork build_network(const Network& n, const std::filesystem::path& cache_dir,
                           const NetconvertOptions& options = {});

/// Writes `text` as <cache_dir>/<stem>-<hash><extension> unless that file exists; returns its path.
std::filesystem::path cache_text_file(const std::filesystem::path& cache_dir,
                                      const std::string& stem, const std::string& extension,
                                      const std::string& text);

}  // namespace merge::sumo
