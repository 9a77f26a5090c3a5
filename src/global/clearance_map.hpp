// Distance from each cell of the explored grid to the nearest occupied cell (centre to centre),
// capped: an exact Euclidean distance transform (Felzenszwalb and Huttenlocher's two 1D passes)
// kept up to date by recomputing only the window around the cells whose occupancy a frame
// changed. The global path inflates obstacles by the robot's footprint with it and prefers the
// middle of corridors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "global/zeroed_cells.hpp"

namespace rb5 {

class ClearanceMap {
 public:
  /// Distances beyond `cap_m` are reported as cap_m (only nearer ones matter to a path).
  /// Throws std::invalid_argument unless cap_m is finite and > 0.
  explicit ClearanceMap(double cap_m);

  /// Brings the distances up to date with `grid`'s change log (cells whose occupancy changed,
  /// and everything within the cap of them); the whole touched area when the grid is new, its
  /// log overflowed or request_rebuild() was called. Does not clear the log.
  void update(const ExploredGrid& grid);
  void request_rebuild() { rebuild_pending_ = true; }

  /// [m], in [0, cap_m]; 0 on an occupied cell; cap_m outside the grid.
  double clearance_m(const GridIndex& index) const;
  double cap_m() const { return cap_m_; }
  /// Cells recomputed by the last update() (for benchmarks and tests).
  std::size_t last_window_cells() const { return last_window_cells_; }

 private:
  std::size_t flat(const GridIndex& i) const {
    return static_cast<std::size_t>(i.iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i.ix);
  }
  bool same_geometry(const ExploredGrid& grid) const;
  /// Exact distances for the cells in [lo, hi] (inclusive), from the occupied cells within the
  /// cap of that box.
  void recompute(const ExploredGrid& grid, GridIndex lo, GridIndex hi);

  double cap_m_;
  int cap_cells_;
  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 0.0;
  Vec2 origin_map_ = Vec2::Zero();
  /// Per grid cell: cap_m - clearance (zero pages = at the cap: nothing near).
  ZeroedCells<float> closeness_m_;
  bool rebuild_pending_ = true;
  std::size_t last_window_cells_ = 0;
  // Distance transform buffers (window-sized, reused).
  std::vector<float> squared_;  ///< column pass: squared distance in cells^2 over the window
  // One row or column of the 1D transform, in double: "far" (1e20) plus a squared index must
  // not swallow the index.
  std::vector<double> line_f_;
  std::vector<double> line_d_;
  std::vector<double> line_z_;
  std::vector<int> line_v_;
};

}  // namespace rb5
