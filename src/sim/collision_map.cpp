#include "sim/collision_map.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace rb5::sim {

namespace {

// Distance from each cell centre to the nearest blocking cell centre, the cells beyond the grid's
// edge included (the nearest one is straight across the nearest side).
std::vector<float> clearance_field_m(const HeightGrid& grid,
                                     const std::vector<std::uint8_t>& blocking) {
  std::vector<float> clearance =
      distance_to_mask_m(blocking, grid.width, grid.height, grid.resolution_m);
  const double res = grid.resolution_m;
  for (int iy = 0; iy < grid.height; ++iy) {
    const int to_y = std::min(iy + 1, grid.height - iy);
    for (int ix = 0; ix < grid.width; ++ix) {
      const int to_edge = std::min({ix + 1, grid.width - ix, to_y});
      float& c = clearance[grid.index(ix, iy)];
      c = std::min(c, static_cast<float>(to_edge * res));
    }
  }
  return clearance;
}

}  // namespace

CollisionMap::CollisionMap(const HeightGrid& grid, const RobotConfig& robot)
    : CollisionMap(grid, robot, shared_fields(grid, robot.clearance_m)) {}

CollisionMap::CollisionMap(const HeightGrid& grid, const RobotConfig& robot, Fields fields)
    : grid_(grid),
      robot_(robot),
      blocking_(std::move(fields.blocking)),
      clearance_m_(std::move(fields.clearance_m)),
      circumradius_m_(0.5 * std::hypot(robot.length_m, robot.width_m)) {}

CollisionMap::Fields CollisionMap::shared_fields(const HeightGrid& grid, double clearance_m) {
  // The last grid's fields, kept for the next map built from the same cells: a run builds them
  // for the same map two or three times (load_world's start checks, then the Simulation), and the
  // distance transform is the set-up's largest cost on a big map. Reused only for a byte-equal
  // blocking mask of the same size and cell size, which gives the same field, so the result is
  // exactly what a fresh computation gives.
  static std::mutex mutex;
  static Fields last;
  static int last_width = 0, last_height = 0;
  static double last_resolution_m = 0.0;
  auto blocking =
      std::make_shared<const std::vector<std::uint8_t>>(blocking_mask(grid, clearance_m));
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (last.blocking && last_width == grid.width && last_height == grid.height &&
        last_resolution_m == grid.resolution_m && *last.blocking == *blocking) {
      return last;
    }
  }
  Fields fields{blocking,
                std::make_shared<const std::vector<float>>(clearance_field_m(grid, *blocking))};
  const std::lock_guard<std::mutex> lock(mutex);
  last = fields;
  last_width = grid.width;
  last_height = grid.height;
  last_resolution_m = grid.resolution_m;
  return fields;
}

CollisionMap::CollisionMap(const CollisionMap& same_grid, const RobotConfig& robot)
    : grid_(same_grid.grid_),
      robot_(robot),
      blocking_(robot.clearance_m == same_grid.robot_.clearance_m
                    ? same_grid.blocking_
                    : std::make_shared<const std::vector<std::uint8_t>>(
                          blocking_mask(grid_, robot.clearance_m))),
      clearance_m_(
          robot.clearance_m == same_grid.robot_.clearance_m
              ? same_grid.clearance_m_
              : std::make_shared<const std::vector<float>>(clearance_field_m(grid_, *blocking_))),
      circumradius_m_(0.5 * std::hypot(robot.length_m, robot.width_m)) {}

double CollisionMap::clearance_m(int ix, int iy) const {
  if (!grid_.contains(ix, iy)) return 0.0;
  return (*clearance_m_)[grid_.index(ix, iy)];
}

double CollisionMap::clearance_m(const Vec2& p_map) const {
  const GridIndex c = grid_.cell_of(p_map);
  return clearance_m(c.ix, c.iy);
}

bool CollisionMap::inside_margin(const Vec2& p_map, double margin_m) const {
  return p_map.x() - margin_m >= grid_.origin_map.x() &&
         p_map.y() - margin_m >= grid_.origin_map.y() &&
         p_map.x() + margin_m <= grid_.origin_map.x() + grid_.width_m() &&
         p_map.y() + margin_m <= grid_.origin_map.y() + grid_.height_extent_m();
}

bool CollisionMap::collides(const Pose2& pose_map) const {
  const double res = grid_.resolution_m;
  // Cells are squares: a blocking cell touches the rectangle when its centre lies within the
  // rectangle grown by half a cell (exact along the axes, slightly conservative at corners).
  const GridIndex centre = grid_.cell_of(pose_map.position());
  if (grid_.contains(centre.ix, centre.iy) &&
      clearance_m(pose_map.position()) > circumradius_m_ + res &&
      inside_margin(pose_map.position(), circumradius_m_ + res)) {
    return false;
  }
  const double half_l = 0.5 * robot_.length_m + 0.5 * res;
  const double half_w = 0.5 * robot_.width_m + 0.5 * res;
  const double reach = circumradius_m_ + res;
  const GridIndex lo = grid_.cell_of(pose_map.position() - Vec2(reach, reach));
  const GridIndex hi = grid_.cell_of(pose_map.position() + Vec2(reach, reach));
  const double c = std::cos(pose_map.yaw_rad), s = std::sin(pose_map.yaw_rad);
  // The world ends at the grid's edge: a footprint reaching beyond it is a collision.
  const Vec2 lo_map = grid_.origin_map,
             hi_map = lo_map + Vec2(grid_.width_m(), grid_.height_extent_m());
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const double ax = sx * 0.5 * robot_.length_m, ay = sy * 0.5 * robot_.width_m;
      const Vec2 corner(pose_map.x_m + c * ax - s * ay, pose_map.y_m + s * ax + c * ay);
      if (corner.x() < lo_map.x() || corner.y() < lo_map.y() || corner.x() > hi_map.x() ||
          corner.y() > hi_map.y()) {
        return true;
      }
    }
  }
  const std::uint8_t* blocking = blocking_->data();
  for (int iy = std::max(lo.iy, 0); iy <= std::min(hi.iy, grid_.height - 1); ++iy) {
    for (int ix = std::max(lo.ix, 0); ix <= std::min(hi.ix, grid_.width - 1); ++ix) {
      if (!blocking[grid_.index(ix, iy)]) continue;
      const Vec2 d = grid_.centre_of(ix, iy) - pose_map.position();
      const double along = c * d.x() + s * d.y();
      const double across = -s * d.x() + c * d.y();
      if (std::abs(along) < half_l && std::abs(across) < half_w) return true;
    }
  }
  return false;
}

}  // namespace rb5::sim
