// Value, gradient and Hessian of the path functions (paper Definition 1, Eq. 9).
#include "path/path_function.hpp"

#include <cmath>

namespace rb5 {
namespace {

// The cubic in its origin frame: y(x) = a x^3 + b x^2 + c x + d on [0, x_end], continued by its
// tangent lines beyond the ends so that phi is C1 everywhere (y'' is zero outside).
struct CubicLocal {
  double y, dy, ddy;
};

CubicLocal cubic_local(const CubicPath& k, double x) {
  if (x < 0.0) {
    return {k.d + k.c * x, k.c, 0.0};
  }
  if (x > k.x_end_m) {
    const double xe = k.x_end_m;
    const double ye = ((k.a * xe + k.b) * xe + k.c) * xe + k.d;
    const double se = (3.0 * k.a * xe + 2.0 * k.b) * xe + k.c;
    return {ye + se * (x - xe), se, 0.0};
  }
  return {((k.a * x + k.b) * x + k.c) * x + k.d, (3.0 * k.a * x + 2.0 * k.b) * x + k.c,
          6.0 * k.a * x + 2.0 * k.b};
}

Mat2 rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Mat2 r;
  r << c, -s, s, c;
  return r;
}

struct ValueVisitor {
  const Vec2& p;
  double operator()(const LinePath& l) const {
    return -std::sin(l.heading_rad) * (p.x() - l.point_map.x()) +
           std::cos(l.heading_rad) * (p.y() - l.point_map.y());
  }
  double operator()(const CirclePath& c) const {
    return ((p - c.centre_map).squaredNorm() - c.radius_m * c.radius_m) / (2.0 * c.radius_m);
  }
  double operator()(const CubicPath& k) const {
    const Vec2 q = k.origin_map.to_child(p);
    return cubic_local(k, q.x()).y - q.y();  // Eq. 9 with p_x = 0 in the origin frame
  }
};

struct GradientVisitor {
  const Vec2& p;
  Vec2 operator()(const LinePath& l) const {
    return {-std::sin(l.heading_rad), std::cos(l.heading_rad)};
  }
  Vec2 operator()(const CirclePath& c) const { return (p - c.centre_map) / c.radius_m; }
  Vec2 operator()(const CubicPath& k) const {
    // grad_map = R grad_local, grad_local = (y'(x), -1).
    const Vec2 q = k.origin_map.to_child(p);
    return rotation(k.origin_map.yaw_rad) * Vec2(cubic_local(k, q.x()).dy, -1.0);
  }
};

struct HessianVisitor {
  const Vec2& p;
  Mat2 operator()(const LinePath&) const { return Mat2::Zero(); }
  Mat2 operator()(const CirclePath& c) const { return Mat2::Identity() / c.radius_m; }
  Mat2 operator()(const CubicPath& k) const {
    // H_map = R H_local R^T, H_local = [[y''(x), 0], [0, 0]].
    const Vec2 q = k.origin_map.to_child(p);
    Mat2 h = Mat2::Zero();
    h(0, 0) = cubic_local(k, q.x()).ddy;
    const Mat2 r = rotation(k.origin_map.yaw_rad);
    return r * h * r.transpose();
  }
};

}  // namespace

double path_value(const PathFunction& phi, const Vec2& p_map) {
  return std::visit(ValueVisitor{p_map}, phi);
}
Vec2 path_gradient(const PathFunction& phi, const Vec2& p_map) {
  return std::visit(GradientVisitor{p_map}, phi);
}
Mat2 path_hessian(const PathFunction& phi, const Vec2& p_map) {
  return std::visit(HessianVisitor{p_map}, phi);
}

}  // namespace rb5
