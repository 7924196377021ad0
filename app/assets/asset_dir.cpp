#include "assets/asset_dir.hpp"

#include <cstdlib>
#include <system_error>

namespace merge::assets {

std::vector<std::filesystem::path> search_path(const std::filesystem::path& exe_dir) {
  return {exe_dir.parent_path() / "share" / "merge-studio" / "assets", exe_dir / "assets"};
}

std::filesystem::path executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

std::string check_assets_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return dir.string() + " is not a folder";
  std::string missing;
  for (const char* f : kRequiredFiles)
    if (!std::filesystem::is_regular_file(dir / f, ec))
      missing += (missing.empty() ? "" : ", ") + std::string(f);
  return missing.empty() ? std::string() : dir.string() + " lacks " + missing;
}

std::filesystem::path find_assets_dir(std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return std::filesystem::path();
  };
  if (const char* env = std::getenv(kAssetsEnv); env != nullptr && *env != '\0') {
    const std::string problem = check_assets_dir(env);
    if (!problem.empty()) return fail(std::string(kAssetsEnv) + " is set but " + problem);
    return std::filesystem::path(env);
  }
  const std::filesystem::path exe_dir = executable_dir();
  if (exe_dir.empty()) return fail("cannot find the assets folder: /proc/self/exe is unreadable");
  std::string looked;
  for (const auto& dir : search_path(exe_dir)) {
    const std::string problem = check_assets_dir(dir);
    if (problem.empty()) return std::filesystem::weakly_canonical(dir);
    looked += "\n  " + problem;
  }
  return fail("cannot find the assets folder (fonts.json, theme.json, icon.png); looked at:" +
              looked + "\n  (set " + kAssetsEnv + " to the folder)");
}

}  // namespace merge::assets
