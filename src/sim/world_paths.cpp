#include "sim/world_paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace rb5::sim {

std::vector<std::string> world_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("RB5_WORLDS_DIR"); env != nullptr && *env != '\0') {
    dirs.emplace_back(env);
  }
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path dir = exe.parent_path();
    dirs.push_back((dir / "worlds").string());
    dirs.push_back((dir.parent_path() / "worlds").string());
    dirs.push_back((dir.parent_path() / "share" / "rb5" / "worlds").string());
  }
  dirs.emplace_back(RB5_WORLDS_SOURCE_DIR);
  return dirs;
}

std::string resolve_world_path(const std::string& world) {
  std::error_code ec;
  // Something at that path: the loader reads it, or says why not (a FIFO, a folder).
  if (std::filesystem::exists(world, ec)) return world;
  const bool bare = std::filesystem::path(world).parent_path().empty();
  std::string looked;
  if (bare) {
    const std::string file =
        std::filesystem::path(world).extension() == ".yaml" ? world : world + ".yaml";
    for (const std::string& dir : world_search_dirs()) {
      const std::filesystem::path p = std::filesystem::path(dir) / file;
      if (std::filesystem::is_regular_file(p, ec)) return p.string();
      looked += "\n  " + p.string();
    }
  }
  throw std::runtime_error(world + ": world file not found" +
                           (looked.empty() ? std::string() : " (looked in:" + looked + ")"));
}

}  // namespace rb5::sim
