#include "station/robot_map.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::station {

bool RobotMap::add(const radio::MapTile& tile, std::uint64_t seq) {
  const Key key{std::lround(tile.origin_x_m / 0.02), std::lround(tile.origin_y_m / 0.02),
                tile.cell_cm};
  auto it = tiles_.find(key);
  if (it == tiles_.end()) {
    if (tiles_.size() >= max_tiles_) {
      ++dropped_;
      return false;
    }
    tiles_.emplace(key, Stored{tile, seq});
    return true;
  }
  if (it->second.tile != tile) it->second = {tile, seq};  // a resent, unchanged tile is not news
  return true;
}

nlohmann::json RobotMap::tiles_since(std::uint64_t from) const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [key, stored] : tiles_)
    if (stored.seq >= from) out.push_back(tile_json(stored.tile));
  return out;
}

std::optional<double> RobotMap::free_area_m2() const {
  if (tiles_.empty()) return std::nullopt;
  int finest_cm = 255;
  for (const auto& [key, stored] : tiles_) finest_cm = std::min(finest_cm, stored.tile.cell_cm);
  std::size_t free = 0;
  for (const auto& [key, stored] : tiles_) {
    if (stored.tile.cell_cm != finest_cm) continue;
    for (const radio::MapCell c : stored.tile.cells) free += c == radio::MapCell::free ? 1 : 0;
  }
  const double cell_m = finest_cm / 100.0;
  return static_cast<double>(free) * cell_m * cell_m;
}

nlohmann::json RobotMap::path_json() const {
  nlohmann::json out = nlohmann::json::array();
  if (!path_) return out;
  for (int i = 0; i < path_->count && i < radio::kPathPreviewPoints; ++i) {
    const auto& p = path_->points[static_cast<std::size_t>(i)];
    out.push_back({p.x_m, p.y_m});
  }
  return out;
}

nlohmann::json tile_json(const radio::MapTile& tile) {
  std::string cells(tile.cells.size(), '0');
  for (std::size_t i = 0; i < tile.cells.size(); ++i)
    cells[i] = static_cast<char>('0' + static_cast<int>(tile.cells[i]));
  return {{"x", tile.origin_x_m},
          {"y", tile.origin_y_m},
          {"cell_m", tile.cell_cm / 100.0},
          {"cells", std::move(cells)}};
}

}  // namespace rb5::station
