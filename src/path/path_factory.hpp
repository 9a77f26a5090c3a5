// Construction helpers for the path functions of path_function.hpp.
#pragma once

#include "path/path_function.hpp"

namespace rb5 {

/// The Eq. 9 cubic through the robot at `origin_map`, tangent to its heading (c = d = 0), ending
/// at `end_origin` (given in the origin's frame, x_end > 0) with slope `end_slope` there
/// (dy/dx in the origin frame: the cubic's one free degree of freedom). Throws
/// std::invalid_argument when x_end <= 0 or a value is not finite.
CubicPath make_cubic(const Pose2& origin_map, const Vec2& end_origin, double end_slope);

/// The line along the heading of `pose_map` (through its position).
LinePath make_line(const Pose2& pose_map);
/// The line from `from_map` towards `to_map` (distinct points).
LinePath make_line(const Vec2& from_map, const Vec2& to_map);

/// Curvature of the zero level set at a point of it:  kappa = |grad^T E H E^T grad| / |grad|^3.
/// For a cubic this is |y''| / (1 + y'^2)^1.5 [1/m].
double path_curvature(const PathFunction& phi, const Vec2& p_map);

/// Largest curvature of the zero level set [1/m]: 0 for a line, 1/r for a circle, the maximum
/// over [0, x_end] for a cubic.
double max_path_curvature(const PathFunction& phi);

}  // namespace rb5
