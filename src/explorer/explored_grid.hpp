// The explored region P of Algorithm 1 (Line 10) as a 2D grid in the map frame: each cell is
// unknown, seen free, or seen occupied (an obstacle point fell in it). Frontiers are free cells
// next to unknown ones; with a boundary V, only cells inside V count.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "common/geometry.hpp"
#include "common/polygon.hpp"
#include "perception/scan.hpp"

namespace rb5 {

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct GridIndex {
  int ix = 0;
  int iy = 0;
  bool operator==(const GridIndex&) const = default;
};

class ExploredGrid {
 public:
  ExploredGrid() = default;
  /// A square grid of `size_m` with `cell_m` cells whose centre is `centre_map`.
  ExploredGrid(const Vec2& centre_map, double size_m, double cell_m);

  int width() const { return width_; }
  int height() const { return height_; }
  double cell_m() const { return cell_m_; }
  Vec2 origin_map() const { return origin_map_; }  ///< corner of cell (0, 0)
  bool empty() const { return width_ == 0; }

  std::optional<GridIndex> index_of(const Vec2& p_map) const;
  Vec2 centre_of(const GridIndex& index) const;
  CellState at(const GridIndex& index) const { return cells_[flat(index)]; }
  CellState at(const Vec2& p_map) const;
  bool inside_bounds(const GridIndex& index) const;

  /// Line 10, P <- P u Psi(Q^V_t): marks the seen free space of `scan` (the field-of-view wedge
  /// clipped by the free-space profile, observed bins only) free and its obstacle points
  /// occupied. `pose_map` is base_link in map at the scan's time. Returns the newly seen area
  /// [m^2]. An occupied cell stays occupied.
  double mark_scan(const Scan& scan, const Pose2& pose_map);
  /// Ray clearing in mark_scan(): an occupied cell that a free ray of the scan passes through at
  /// a camera range of at least `from_m` and at least `short_m` short of the ray's end becomes
  /// free again (a wall copy left by SLAM drift, a noise return). Cells nearer than `from_m` are
  /// never cleared: there the camera's vertical view misses part of the height band (an
  /// overhang seen from afar stays remembered). from_m = +inf disables clearing.
  void set_clearing(double from_m, double short_m);
  /// Marks the unknown cells whose centre lies under the robot's footprint (base_link at
  /// `pose_map`, rectangle +-half_length x +-half_width) free: the robot stands there. Occupied
  /// cells stay occupied (with pose drift the believed footprint can overlap a wall).
  void mark_footprint_free(const Pose2& pose_map, double half_length_m, double half_width_m);
  /// Sets one cell's state directly, keeping the counts, the touched area and the change log
  /// right: for hand-drawn grids (tests) and for replaying a recorded grid (benchmarks). Throws
  /// std::out_of_range for a cell outside the grid.
  void set_cell(const GridIndex& index, CellState state);
  /// Of the area the last mark_scan() newly saw, the part inside the boundary [m^2] (all of it
  /// without a boundary).
  double last_gain_in_boundary_m2() const { return last_gain_in_boundary_m2_; }

  /// Restricts coverage to the polygon V (map frame) and frontiers to V widened by
  /// `frontier_tolerance_m`: V is fixed in the map frame while the SLAM map drifts until a loop
  /// closure, so ground seen just outside V may be inside it in truth (a drifted tunnel).
  /// Empty = no boundary.
  void set_boundary(const std::vector<Vec2>& polygon_map, double frontier_tolerance_m = 0.0);
  const std::vector<Vec2>& boundary() const { return boundary_; }
  bool inside_boundary(const GridIndex& index) const;
  /// Inside V or within the frontier tolerance of it (everywhere without a boundary).
  bool inside_frontier_zone(const GridIndex& index) const;

  std::size_t free_cells() const { return free_cells_; }
  /// Free area seen [m^2].
  double explored_area_m2() const;
  /// With a boundary: seen free cells inside V / cells inside V that are not occupied. NaN without.
  double boundary_coverage() const;

  /// Cells touched so far span [min, max] (inclusive); empty grid -> min > max.
  GridIndex touched_min() const { return touched_min_; }
  GridIndex touched_max() const { return touched_max_; }

  /// Observation epochs: a SLAM correction (loop closure) starts a new one. A cell last seen
  /// in an earlier epoch was placed with the pose error the correction removed: stale.
  void new_epoch() { ++epoch_; }
  bool is_current(const GridIndex& index) const { return cell_epoch_[flat(index)] == epoch_; }

  /// A free cell with an unknown 4-neighbour (both in the frontier zone when there is a boundary).
  bool is_frontier(const GridIndex& index) const;

  /// Change log for incremental consumers (the global layer's frontier and clearance maps): every
  /// cell whose state changed (mark_scan, mark_footprint_free, ray clearing) since the last
  /// clear_changed(), in order, a cell possibly more than once. It holds at most
  /// kMaxChangedCells entries (reserved once: logging never allocates); past that, or after
  /// set_boundary() (which moves the frontier zone), changed_overflow() is true and a consumer
  /// must rebuild from the whole grid instead.
  static constexpr std::size_t kMaxChangedCells = std::size_t{1} << 17;
  const std::vector<GridIndex>& changed_cells() const { return changed_; }
  bool changed_overflow() const { return changed_overflow_; }
  void clear_changed() {
    changed_.clear();
    changed_overflow_ = false;
  }

 private:
  std::size_t flat(const GridIndex& i) const {
    return static_cast<std::size_t>(i.iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i.ix);
  }
  void touch(const GridIndex& i);
  void log_change(const GridIndex& i) {
    if (changed_.size() < kMaxChangedCells) {
      changed_.push_back(i);
    } else {
      changed_overflow_ = true;
    }
  }
  double set_free(const GridIndex& i);
  void clear_occupied(const GridIndex& i);

  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 0.1;
  Vec2 origin_map_ = Vec2::Zero();
  std::vector<CellState> cells_;
  std::vector<std::uint8_t> cell_epoch_;  ///< epoch of the last observation (wraps at 256)
  std::uint8_t epoch_ = 1;                ///< cells never seen hold 0 until the first wrap
  static constexpr std::uint8_t kOutside = 0, kToleranceBand = 1, kInsideV = 2;
  std::vector<std::uint8_t> in_boundary_;  ///< per cell, one of the above (empty without V)
  std::vector<Vec2> boundary_;
  std::size_t boundary_cells_ = 0;
  std::size_t free_cells_ = 0;
  double last_gain_in_boundary_m2_ = 0.0;
  double clear_from_m_ = std::numeric_limits<double>::infinity();
  double clear_short_m_ = 0.2;
  std::size_t free_in_boundary_ = 0;
  std::size_t occupied_in_boundary_ = 0;
  GridIndex touched_min_{1, 1};
  GridIndex touched_max_{0, 0};
  std::vector<GridIndex> changed_;
  bool changed_overflow_ = false;
};

}  // namespace rb5
