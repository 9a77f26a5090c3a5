// Collision checks of the robot's rectangular footprint against the cells that block it
// (height >= clearance), in the `map` frame. Precomputes the clearance of every cell (distance to
// the nearest blocking cell, the cells beyond the grid's edge included: the world ends in a wall
// there) so that most checks are one lookup. The field of the last grid built is kept and reused
// for a grid with the same blocking cells (a run builds it for the same map more than once).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "sim/height_grid.hpp"

namespace rb5::sim {

class CollisionMap {
 public:
  CollisionMap(const HeightGrid& grid, const RobotConfig& robot);
  /// The same grid for another footprint (the operator's, grown by its margin): the blocking
  /// cells and their distance transform are shared when the clearance height is the same (the
  /// transform is the set-up's largest cost on a big map), computed again otherwise.
  CollisionMap(const CollisionMap& same_grid, const RobotConfig& robot);

  /// True when the footprint (length x width rectangle centred on base_link) at `pose_map`
  /// overlaps a blocking cell or reaches beyond the grid (the world ends there).
  bool collides(const Pose2& pose_map) const;
  /// Distance [m] from a point to the nearest blocking cell centre, counting the cells beyond the
  /// edge as blocking (0 outside the grid).
  double clearance_m(const Vec2& p_map) const;
  double clearance_m(int ix, int iy) const;
  /// The clearance (to the nearest blocking cell's centre, as clearance_m() measures it) at which
  /// the footprint's width fits [m]: half the width plus half a cell. collides() counts a cell as
  /// the square it is, so a centre nearer than this to a blocking cell's centre collides at every
  /// heading (the cell lies within the rectangle grown by half a cell, whichever way it turns).
  double fit_clearance_m() const { return robot_.half_width_m() + 0.5 * grid_.resolution_m; }
  /// True for blocking cells and beyond the grid's edge.
  bool blocked(int ix, int iy) const {
    return !grid_.contains(ix, iy) || (*blocking_)[grid_.index(ix, iy)] != 0;
  }
  const HeightGrid& grid() const { return grid_; }
  const RobotConfig& robot() const { return robot_; }
  const std::vector<float>& clearance_grid_m() const { return *clearance_m_; }

 private:
  /// The blocking cells and their clearance field, shared by maps of the same cells.
  struct Fields {
    std::shared_ptr<const std::vector<std::uint8_t>> blocking;
    std::shared_ptr<const std::vector<float>> clearance_m;
  };
  CollisionMap(const HeightGrid& grid, const RobotConfig& robot, Fields fields);
  /// The fields of `grid` for this clearance height: the last ones computed when their blocking
  /// mask is the same, else computed (and kept for the next call).
  static Fields shared_fields(const HeightGrid& grid, double clearance_m);
  bool inside_margin(const Vec2& p_map, double margin_m) const;

  const HeightGrid& grid_;
  RobotConfig robot_;
  std::shared_ptr<const std::vector<std::uint8_t>> blocking_;
  std::shared_ptr<const std::vector<float>> clearance_m_;
  double circumradius_m_ = 0.0;
};

}  // namespace rb5::sim
