// A ROS-style cost grid (costmap_2d values) cut from the explored grid: what explore_lite reads
// from the SLAM map topic through its translation table (free 0, occupied 254, unknown 255).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"

namespace rb5::baselines {

inline constexpr std::uint8_t kFreeSpace = 0;
inline constexpr std::uint8_t kLethal = 254;
inline constexpr std::uint8_t kNoInformation = 255;

struct CostGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  Vec2 origin_map = Vec2::Zero();  ///< corner of cell (0, 0)
  std::vector<std::uint8_t> cost;  ///< row-major, width * height

  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(ix);
  }
  /// costmap_2d's mapToWorld: the cell's centre.
  Vec2 centre_of(int ix, int iy) const {
    return origin_map + resolution_m * Vec2(ix + 0.5, iy + 0.5);
  }
  /// costmap_2d's worldToMap; false outside.
  bool cell_of(const Vec2& p_map, int& ix, int& iy) const;
};

/// The explored grid's touched cells and the cell of `robot_map` (plus `margin_cells` of unknown
/// around them) as a cost grid.
CostGrid cost_grid_from(const ExploredGrid& grid, const Vec2& robot_map, int margin_cells = 2);

/// A grid from rows of characters, top row first: '.' free, '#' occupied, anything else unknown
/// (for tests and examples). Cell (0, 0) is the bottom-left character.
CostGrid cost_grid_from_rows(const std::vector<const char*>& rows, double resolution_m,
                             const Vec2& origin_map = Vec2::Zero());

}  // namespace rb5::baselines
