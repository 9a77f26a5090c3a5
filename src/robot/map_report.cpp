#include "robot/map_report.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rb5::robot {
namespace {

constexpr int kSide = radio::kMapTileSide;

bool within(double v, double lo, double hi) {
  return v >= lo && v <= hi;  // false for NaN
}

/// The state of the tile cell [x0, x0 + c) x [y0, y0 + c) from the grid cells it covers.
radio::MapCell summarise_cell(const ExploredGrid& grid, double x0, double y0, double c) {
  const double g = grid.cell_m();
  const Vec2 o = grid.origin_map();
  if (c <= g) {  // as fine as the grid or finer: the grid cell under the centre
    const auto i = grid.index_of(Vec2(x0 + 0.5 * c, y0 + 0.5 * c));
    if (!i) return radio::MapCell::unknown;
    return static_cast<radio::MapCell>(grid.at(*i));
  }
  const int ix0 = std::max(0, static_cast<int>(std::ceil((x0 - o.x()) / g - 0.5)));
  const int iy0 = std::max(0, static_cast<int>(std::ceil((y0 - o.y()) / g - 0.5)));
  const int ix1 = std::min(grid.width(), static_cast<int>(std::ceil((x0 + c - o.x()) / g - 0.5)));
  const int iy1 = std::min(grid.height(), static_cast<int>(std::ceil((y0 + c - o.y()) / g - 0.5)));
  int free = 0, occupied = 0;
  for (int iy = iy0; iy < iy1; ++iy) {
    for (int ix = ix0; ix < ix1; ++ix) {
      const CellState s = grid.at(GridIndex{ix, iy});
      free += s == CellState::kFree;
      occupied += s == CellState::kOccupied;
    }
  }
  if (free + occupied == 0) return radio::MapCell::unknown;
  return occupied > free ? radio::MapCell::occupied : radio::MapCell::free;
}

bool all_unknown(const radio::MapTile& tile) {
  return std::all_of(tile.cells.begin(), tile.cells.end(),
                     [](radio::MapCell c) { return c == radio::MapCell::unknown; });
}

}  // namespace

std::string validate(const MapReportConfig& c) {
  if (c.cell_cm < 1 || c.cell_cm > 255) return "cell_cm must be 1..255";
  if (!within(c.tile_interval_s, 0.01, 3600.0)) return "tile_interval_s must be 0.01..3600 s";
  if (!within(c.refresh_s, 1.0, 86400.0)) return "refresh_s must be 1..86400 s";
  if (!within(c.path_interval_s, 0.05, 3600.0)) return "path_interval_s must be 0.05..3600 s";
  if (c.tiles_examined_per_call < 1 || c.tiles_examined_per_call > 4096)
    return "tiles_examined_per_call must be 1..4096";
  return {};
}

MapReportConfig wifi_map_report() {
  return {};
}

MapReportConfig lora_map_report() {
  MapReportConfig c;
  c.cell_cm = 200;
  c.tile_interval_s = 30.0;
  c.refresh_s = 300.0;  // unchanged tiles again every 5 min (a page opened late fills in)
  c.path_interval_s = 30.0;
  return c;
}

radio::MapTile summarise_tile(const ExploredGrid& grid, double origin_x_m, double origin_y_m,
                              int cell_cm) {
  radio::MapTile tile;
  tile.origin_x_m = origin_x_m;
  tile.origin_y_m = origin_y_m;
  tile.cell_cm = cell_cm;
  const double c = cell_cm / 100.0;
  for (int row = 0; row < kSide; ++row)
    for (int col = 0; col < kSide; ++col)
      tile.cells[static_cast<std::size_t>(row * kSide + col)] =
          summarise_cell(grid, origin_x_m + col * c, origin_y_m + row * c, c);
  return tile;
}

radio::PathPreview preview_of(const std::vector<Vec2>& path_map) {
  radio::PathPreview p;
  std::vector<Vec2> points;
  for (const Vec2& v : path_map)
    if (v.allFinite()) points.push_back(v);
  const int n = static_cast<int>(points.size());
  p.count = std::min(n, radio::kPathPreviewPoints);
  for (int k = 0; k < p.count; ++k) {
    // Evenly by index from the start to the end: the end of the path is always shown.
    const int i =
        p.count == 1 ? 0 : static_cast<int>(std::lround(1.0 * k * (n - 1) / (p.count - 1)));
    const Vec2& v = points[static_cast<std::size_t>(i)];
    p.points[static_cast<std::size_t>(k)] = {std::clamp(v.x(), -655.0, 655.0),
                                             std::clamp(v.y(), -655.0, 655.0)};
  }
  return p;
}

MapReporter::MapReporter(MapReportConfig config) : config_(config) {
  if (auto e = validate(config_); !e.empty()) throw std::invalid_argument("map report: " + e);
}

std::optional<radio::Message> MapReporter::next(const ExploredGrid& grid,
                                                const std::vector<Vec2>& path_map, double now_s) {
  undo_.reset();
  if (now_s >= next_path_s_) {
    const radio::PathPreview preview = preview_of(path_map);
    if (!last_path_ || *last_path_ != preview || now_s >= next_path_s_ + config_.refresh_s) {
      undo_ = Undo{true, last_path_, {}, std::nullopt};
      next_path_s_ = now_s + config_.path_interval_s;
      last_path_ = preview;
      return preview;
    }
  }
  if (grid.empty() || now_s < next_tile_s_) return std::nullopt;
  if (auto tile = next_tile(grid, now_s)) {
    next_tile_s_ = now_s + config_.tile_interval_s;
    ++tiles_sent_;
    return *tile;
  }
  return std::nullopt;
}

void MapReporter::not_sent(double now_s) {
  if (!undo_) return;
  if (undo_->path) {
    next_path_s_ = now_s + std::min(config_.path_interval_s, kRetryS);
    last_path_ = undo_->last_path;
  } else {
    next_tile_s_ = now_s + std::min(config_.tile_interval_s, kRetryS);
    if (undo_->tile)
      sent_[undo_->key] = *undo_->tile;
    else
      sent_.erase(undo_->key);
    --tiles_sent_;
    --cursor_;  // the same tile is examined first next time
  }
  undo_.reset();
}

std::optional<radio::MapTile> MapReporter::next_tile(const ExploredGrid& grid, double now_s) {
  // Tiles on a lattice fixed in the map frame, over the grid's extent.
  const double side_m = kSide * config_.cell_cm / 100.0;
  const Vec2 lo = grid.origin_map();
  const Vec2 hi = lo + Vec2(grid.width(), grid.height()) * grid.cell_m();
  const int tx0 = static_cast<int>(std::floor(lo.x() / side_m));
  const int ty0 = static_cast<int>(std::floor(lo.y() / side_m));
  const int nx = static_cast<int>(std::ceil(hi.x() / side_m)) - tx0;
  const int ny = static_cast<int>(std::ceil(hi.y() / side_m)) - ty0;
  const long count = static_cast<long>(nx) * ny;
  if (count <= 0) return std::nullopt;
  for (int k = 0; k < config_.tiles_examined_per_call && k < count; ++k) {
    const long flat = (cursor_++) % count;
    const int tx = tx0 + static_cast<int>(flat % nx);
    const int ty = ty0 + static_cast<int>(flat / nx);
    radio::MapTile tile = summarise_tile(grid, tx * side_m, ty * side_m, config_.cell_cm);
    const auto key = std::make_pair(tx, ty);
    const auto it = sent_.find(key);
    if (it == sent_.end() && all_unknown(tile)) continue;  // nothing seen there yet
    if (it != sent_.end() && it->second.tile == tile && now_s < it->second.at_s + config_.refresh_s)
      continue;  // the station has it
    undo_ = Undo{false, std::nullopt, key,
                 it == sent_.end() ? std::nullopt : std::optional<Sent>(it->second)};
    sent_[key] = {tile, now_s};
    return tile;
  }
  return std::nullopt;
}

}  // namespace rb5::robot
