// Test helper: a Scan as perception would produce it for a planar scene of wall segments seen from
// a pose (ray cast per bearing bin from the camera's ground position). Only what the planner and
// explorer read is filled: points, obstacles (epsilon clustering), profile, V_t, nearest ahead.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "common/geometry.hpp"
#include "perception/scan.hpp"

namespace rb5::test {

struct Segment {
  Vec2 a_map;
  Vec2 b_map;
};

struct SyntheticCamera {
  double hfov_rad = deg_to_rad(87.0);
  double bin_rad = deg_to_rad(0.25);
  double range_limit_m = 3.0;
  Vec2 camera_base{0.25, 0.0};
  double epsilon_m = 0.15;
  double corridor_half_width_m = 0.381 + 0.05;
  double front_x_m = 0.4955;
  bool blind = false;  ///< every bin unobserved, no points (a frame with no valid depth)
};

/// Segments of a closed axis-aligned box [x0, x1] x [y0, y1].
inline std::vector<Segment> box(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

/// Ray (origin o, unit direction d) against segment [a, b]: distance along the ray, or +inf.
inline double ray_hit(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) < 1e-12) return std::numeric_limits<double>::infinity();
  const Vec2 w = a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double u = (w.x() * d.y() - w.y() * d.x()) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::numeric_limits<double>::infinity();
  return t;
}

inline Scan make_scan(const std::vector<Segment>& walls_map, const Pose2& pose_map,
                      const SyntheticCamera& cam = {}) {
  Scan s;
  const std::size_t bins = static_cast<std::size_t>(std::lround(cam.hfov_rad / cam.bin_rad));
  s.range_limit_m = cam.range_limit_m;
  s.fov_origin_base = cam.camera_base;
  s.fov_right_base = cam.camera_base + cam.range_limit_m * Vec2(std::cos(-cam.hfov_rad / 2),
                                                                std::sin(-cam.hfov_rad / 2));
  s.fov_left_base = cam.camera_base + cam.range_limit_m * Vec2(std::cos(cam.hfov_rad / 2),
                                                               std::sin(cam.hfov_rad / 2));
  s.free_space.origin_base = cam.camera_base;
  s.free_space.bearing_min_rad = -cam.hfov_rad / 2;
  s.free_space.bearing_step_rad = cam.bin_rad;
  s.free_space.range_m.assign(bins, cam.range_limit_m);
  s.free_space.observed.assign(bins, !cam.blind);
  s.nearest_ahead_m = std::numeric_limits<double>::infinity();
  if (cam.blind) return s;
  const Vec2 origin_map = pose_map.to_parent(cam.camera_base);
  for (std::size_t k = 0; k < bins; ++k) {
    const double bearing = s.free_space.bearing_of(k);
    const Vec2 d(std::cos(pose_map.yaw_rad + bearing), std::sin(pose_map.yaw_rad + bearing));
    double t = std::numeric_limits<double>::infinity();
    for (const Segment& w : walls_map) t = std::min(t, ray_hit(origin_map, d, w.a_map, w.b_map));
    if (t > cam.range_limit_m) continue;
    s.free_space.range_m[k] = t;
    const Vec2 p_base = cam.camera_base + t * Vec2(std::cos(bearing), std::sin(bearing));
    s.points.push_back({p_base, bearing, t});
    if (p_base.x() > 0 && std::abs(p_base.y()) <= cam.corridor_half_width_m) {
      s.nearest_ahead_m = std::min(s.nearest_ahead_m, p_base.x() - cam.front_x_m);
    }
  }
  s.valid_points = s.points.size();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (i == 0 || (s.points[i].point_base - s.points[i - 1].point_base).norm() >= cam.epsilon_m) {
      Obstacle o;
      o.first_index = o.last_index = i;
      o.right_vertex_base = o.left_vertex_base = o.nearest_vertex_base = s.points[i].point_base;
      o.nearest_range_m = s.points[i].range_m;
      s.obstacles.push_back(o);
    }
    Obstacle& o = s.obstacles.back();
    o.last_index = i;
    o.left_vertex_base = s.points[i].point_base;
    if (s.points[i].range_m < o.nearest_range_m) {
      o.nearest_range_m = s.points[i].range_m;
      o.nearest_vertex_base = s.points[i].point_base;
    }
  }
  return s;
}

}  // namespace rb5::test
