#include "path/path_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace rb5 {

std::vector<Vec2> sample_path(const PathFunction& phi, double length_m, int max_points) {
  std::vector<Vec2> out;
  const int n = std::max(2, max_points);
  if (const auto* line = std::get_if<LinePath>(&phi)) {
    const Vec2 d(std::cos(line->heading_rad), std::sin(line->heading_rad));
    for (int i = 0; i < n; ++i) out.push_back(line->point_map + d * (length_m * i / (n - 1)));
  } else if (const auto* circle = std::get_if<CirclePath>(&phi)) {
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / (n - 1);
      out.push_back(circle->centre_map + circle->radius_m * Vec2(std::cos(a), std::sin(a)));
    }
  } else if (const auto* cubic = std::get_if<CubicPath>(&phi)) {
    const double x_end = std::isfinite(cubic->x_end_m) ? cubic->x_end_m : length_m;
    for (int i = 0; i < n; ++i) {
      const double x = x_end * i / (n - 1);
      const double y = ((cubic->a * x + cubic->b) * x + cubic->c) * x + cubic->d;
      out.push_back(cubic->origin_map.to_parent(Vec2(x, y)));
    }
  }
  return out;
}

}  // namespace rb5
