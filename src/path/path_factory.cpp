#include "path/path_factory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5 {

CubicPath make_cubic(const Pose2& origin_map, const Vec2& end_origin, double end_slope) {
  if (!origin_map.is_finite() || !end_origin.allFinite() || !std::isfinite(end_slope)) {
    throw std::invalid_argument("make_cubic: non-finite origin, end point or end slope");
  }
  const double xe = end_origin.x(), ye = end_origin.y();
  if (!(xe > 0.0)) {
    throw std::invalid_argument("make_cubic: end point x = " + std::to_string(xe) +
                                " m must be ahead of the origin (> 0)");
  }
  // Eq. 9 with c = d = 0 (through the origin, tangent to its heading). The two conditions
  // y(xe) = ye and y'(xe) = m give  a xe^2 = m - 2 ye / xe  and  b xe = 3 ye / xe - m.
  CubicPath k;
  k.origin_map = origin_map;
  k.a = (end_slope - 2.0 * ye / xe) / (xe * xe);
  k.b = (3.0 * ye / xe - end_slope) / xe;
  k.c = 0.0;
  k.d = 0.0;
  k.x_end_m = xe;
  return k;
}

LinePath make_line(const Pose2& pose_map) {
  return {pose_map.position(), pose_map.yaw_rad};
}

LinePath make_line(const Vec2& from_map, const Vec2& to_map) {
  const Vec2 d = to_map - from_map;
  if (!(d.norm() > 1e-9) || !d.allFinite()) {
    throw std::invalid_argument("make_line: the two points must be finite and distinct");
  }
  return {from_map, std::atan2(d.y(), d.x())};
}

double path_curvature(const PathFunction& phi, const Vec2& p_map) {
  // Curvature of a level set: t = E grad (tangent), kappa = t^T H t / |grad|^3.
  const Vec2 g = path_gradient(phi, p_map);
  const double n = g.norm();
  if (n < 1e-12) return 0.0;
  const Vec2 t(g.y(), -g.x());  // E grad of Eq. 4
  return std::abs(t.dot(path_hessian(phi, p_map) * t)) / (n * n * n);
}

double max_path_curvature(const PathFunction& phi) {
  struct Visitor {
    double operator()(const LinePath&) const { return 0.0; }
    double operator()(const CirclePath& c) const { return 1.0 / c.radius_m; }
    double operator()(const CubicPath& k) const {
      // |y''| / (1 + y'^2)^1.5 over [0, xe]: sampled densely (a cubic has one inflection).
      double best = 0.0;
      constexpr int kSamples = 64;
      for (int i = 0; i <= kSamples; ++i) {
        const double x = k.x_end_m * i / kSamples;
        const double dy = (3.0 * k.a * x + 2.0 * k.b) * x + k.c;
        const double ddy = 6.0 * k.a * x + 2.0 * k.b;
        best = std::max(best, std::abs(ddy) / std::pow(1.0 + dy * dy, 1.5));
      }
      return best;
    }
  };
  return std::visit(Visitor{}, phi);
}

}  // namespace rb5
