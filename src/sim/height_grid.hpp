// The simulated world as a 2.5D grid: one height per square cell, in the `map` frame (the
// simulator's ground-truth frame; the SLAM pose drifts away from it). Height 0 is floor. Cells
// taller than the robot's clearance block it; lower ones are driven over. Beyond the grid's edge
// is a wall (outside_height_m) for everyone: the camera sees it, the footprint collides with it,
// and the coverage truth ends there.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"

namespace rb5::sim {

struct GridIndex {
  int ix = 0;  ///< column, along map x
  int iy = 0;  ///< row, along map y
  bool operator==(const GridIndex&) const = default;
};

struct HeightGrid {
  double resolution_m = 0.05;  ///< cell edge length [m]
  Vec2 origin_map =
      Vec2::Zero();             ///< map-frame position of the lower-left corner of cell (0, 0) [m]
  int width = 0;                ///< cells along map x
  int height = 0;               ///< cells along map y
  std::vector<float> height_m;  ///< per cell, row-major from the bottom row [m above floor]
  std::vector<std::uint8_t> unknown;  ///< per cell: 1 where the source map said "unknown"
  float outside_height_m = 2.5f;      ///< the wall the world ends in, beyond the grid [m]

  void resize(int width_cells, int height_cells) {
    width = width_cells;
    height = height_cells;
    height_m.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
    unknown.assign(height_m.size(), 0);
  }
  std::size_t size() const { return height_m.size(); }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width && iy < height; }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(ix);
  }
  /// The cell holding a map-frame point (may be outside the grid).
  GridIndex cell_of(const Vec2& p_map) const {
    return {static_cast<int>(std::floor((p_map.x() - origin_map.x()) / resolution_m)),
            static_cast<int>(std::floor((p_map.y() - origin_map.y()) / resolution_m))};
  }
  Vec2 centre_of(int ix, int iy) const {
    return {origin_map.x() + (ix + 0.5) * resolution_m, origin_map.y() + (iy + 0.5) * resolution_m};
  }
  /// Height at a cell [m]; outside the grid is a wall (outside_height_m).
  float at(int ix, int iy) const {
    return contains(ix, iy) ? height_m[index(ix, iy)] : outside_height_m;
  }
  float at(const Vec2& p_map) const {
    const GridIndex c = cell_of(p_map);
    return at(c.ix, c.iy);
  }
  double width_m() const { return width * resolution_m; }
  double height_extent_m() const { return height * resolution_m; }
};

/// Cells that block a robot with the given clearance: height >= clearance_m.
std::vector<std::uint8_t> blocking_mask(const HeightGrid& grid, double clearance_m);

/// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012): for every cell, the
/// distance [m] from its centre to the centre of the nearest cell with mask != 0 (a large value
/// when there is none).
std::vector<float> distance_to_mask_m(const std::vector<std::uint8_t>& mask, int width, int height,
                                      double resolution_m);

}  // namespace rb5::sim
