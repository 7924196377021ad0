#pragma once
// Where merge-studio's run-time files are: the folder assets/ of the source tree (fonts.json,
// theme.json, icon.png; assets/README.md). The same binary finds it in the build tree and in an
// installed tree, without a path compiled in.
#include <filesystem>
#include <string>
#include <vector>

namespace merge::assets {

/// Environment variable naming an assets folder to use instead of the search below.
inline constexpr const char* kAssetsEnv = "MERGE_STUDIO_ASSETS";

/// The files a folder must hold to count as the assets folder.
inline constexpr const char* kRequiredFiles[] = {"fonts.json", "theme.json", "icon.png"};

/// The folders searched, in order, for an executable in `exe_dir`:
///   <exe_dir>/../share/merge-studio/assets   the installed tree (cmake --install, the .deb);
///   <exe_dir>/assets                         the build tree (CMake links it to the source tree's
///                                            assets/ next to every executable that needs it).
std::vector<std::filesystem::path> search_path(const std::filesystem::path& exe_dir);

/// The folder of the running executable (/proc/self/exe), or "" if it cannot be read.
std::filesystem::path executable_dir();

/// "" if `dir` holds every kRequiredFiles entry, else what is missing.
std::string check_assets_dir(const std::filesystem::path& dir);

/// The assets folder: $MERGE_STUDIO_ASSETS if set (it must then be complete), else the first
/// complete folder of search_path(executable_dir()). Returns "" and sets *error (naming every
/// place looked at) when there is none.
std::filesystem::path find_assets_dir(std::string* error);

}  // namespace merge::assets
