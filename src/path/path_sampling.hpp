// Points on a path function's zero level set, for drawing it (the ROS markers, the base
// station's path preview).
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "path/path_function.hpp"

namespace rb5 {

/// Points on phi's zero level set (map frame), at most `max_points` (at least 2): a line from
/// its point along its heading for `length_m`, a whole circle, a cubic from its origin to its
/// end (or `length_m` when unbounded).
std::vector<Vec2> sample_path(const PathFunction& phi, double length_m, int max_points);

}  // namespace rb5
