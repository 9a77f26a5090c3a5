// Perception's output for one frame (paper Algorithm 1, Line 3): the local free space Q^V_t as
// obstacles O_1..O_n with their vertices, the field-of-view vertices V_t, and the free-space
// profile over bearing. Everything is on the ground plane in base_link at the frame's time.
// Buffers are reused from frame to frame (no allocation in steady state).
#pragma once

#include <cstddef>
#include <vector>

#include "common/geometry.hpp"

namespace rb5 {

/// A ground-projected obstacle point.
struct ScanPoint {
  Vec2 point_base;     ///< on the ground plane in base_link [m]
  double bearing_rad;  ///< atan2(y, x) seen from the camera's ground position [rad]
  double range_m;      ///< horizontal distance from the camera's ground position [m]
  /// True when this is the edge of a negative obstacle (the floor stops being seen there), not a
  /// return in the height band: a planner treats both the same.
  bool from_negative_obstacle = false;
};

/// One obstacle O_i: consecutive (in bearing) points closer than epsilon to each other.
struct Obstacle {
  std::size_t first_index = 0;  ///< into Scan::points, the smallest bearing (rightmost extreme)
  /// Into Scan::points, the largest bearing (leftmost extreme), inclusive.
  std::size_t last_index = 0;
  Vec2 right_vertex_base = Vec2::Zero();    ///< angular extreme with the smallest bearing
  Vec2 left_vertex_base = Vec2::Zero();     ///< angular extreme with the largest bearing
  Vec2 nearest_vertex_base = Vec2::Zero();  ///< point nearest the camera
  double nearest_range_m = 0.0;
};

/// Where the floor should be seen and is not (a drop, stairs down, a hole): reported as an
/// obstacle the robot must not drive into.
struct NegativeObstacle {
  double bearing_min_rad = 0.0;
  double bearing_max_rad = 0.0;
  double range_m = 0.0;  ///< horizontal distance at which the floor stops being seen
};

/// Free range over bearing, seen from `origin_base` (the camera's ground position): for bin k,
/// bearing = bearing_min_rad + (k + 0.5) * bearing_step_rad, and range_m[k] is the distance to
/// the nearest obstacle point in that bin, or, when nothing was seen, the farthest range at
/// which the image shows the bottom of the height band in that bin (where an obstacle just
/// taller than the clearance would have been seen: the range limit, except in the bins at the
/// image's bottom corners, whose view ends near the robot). A bin with no valid depth at all has
/// observed[k] == false (blind: not known free).
struct FreeSpaceProfile {
  Vec2 origin_base = Vec2::Zero();
  double bearing_min_rad = 0.0;
  double bearing_step_rad = 0.0;
  std::vector<double> range_m;
  std::vector<bool> observed;
  std::size_t size() const { return range_m.size(); }
  double bearing_of(std::size_t k) const {
    return bearing_min_rad + (static_cast<double>(k) + 0.5) * bearing_step_rad;
  }
};

struct Scan {
  /// Obstacle points ordered by bearing (right to left): per bearing bin of the free-space
  /// profile, the nearest return in the height band or the nearer negative-obstacle edge.
  std::vector<ScanPoint> points;
  std::vector<Obstacle> obstacles;  ///< O_1..O_n, ordered by bearing (right to left)
  std::vector<NegativeObstacle> negative_obstacles;
  /// V_t: the limits of the field of view on the ground plane: the camera's ground position,
  /// the right edge at the range limit, the left edge at the range limit.
  Vec2 fov_origin_base = Vec2::Zero();
  Vec2 fov_right_base = Vec2::Zero();
  Vec2 fov_left_base = Vec2::Zero();
  double range_limit_m = 0.0;
  FreeSpaceProfile free_space;
  /// Nearest obstacle point inside the robot's swept corridor straight ahead [m, from the robot
  /// front]; +inf when none.
  double nearest_ahead_m = 0.0;
  std::size_t input_points = 0;  ///< pixels or cloud points read
  std::size_t valid_points = 0;  ///< finite, non-zero, within range
};

}  // namespace rb5
