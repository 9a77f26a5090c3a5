// Path functions phi: R^2 -> R (paper Definition 1). The robot tracks the zero level set
// phi(p) = 0 with the guiding vector field of Eq. 4. Every phi is evaluated at points in the map
// frame; the gradient is d(phi)/d(p_map) and the Hessian its Jacobian.
#pragma once

#include <variant>

#include "common/geometry.hpp"

namespace rb5 {

/// A straight line through `point_map` with direction `heading_rad`:
/// phi(p) = -sin(h) (p_x - q_x) + cos(h) (p_y - q_y)   (signed distance, positive to the left).
struct LinePath {
  Vec2 point_map = Vec2::Zero();
  double heading_rad = 0.0;
};

/// A circle: phi(p) = (|p - c|^2 - r^2) / (2 r)   (about the signed distance near the circle,
/// positive outside).
struct CirclePath {
  Vec2 centre_map = Vec2::Zero();
  double radius_m = 1.0;
};

/// The cubic of Eq. 9 written in the frame of the robot at its creation time (`origin_map`, x
/// along the heading):  phi(x, y) = a x^3 + b x^2 + c x + d - y,  with c = d = 0 so that it
/// passes through the robot tangent to its heading. Beyond [0, x_end_m] it continues as the
/// tangent lines at its ends, so that phi stays defined (and C1) everywhere.
struct CubicPath {
  Pose2 origin_map;
  double a = 0.0;        ///< [1/m^2]
  double b = 0.0;        ///< [1/m]
  double c = 0.0;        ///< [-]
  double d = 0.0;        ///< [m]
  double x_end_m = 1.0;  ///< the end point's x in the origin frame [m]
};

using PathFunction = std::variant<LinePath, CirclePath, CubicPath>;

/// Value, gradient and Hessian of phi at a point in the map frame.
double path_value(const PathFunction& phi, const Vec2& p_map);
Vec2 path_gradient(const PathFunction& phi, const Vec2& p_map);
Mat2 path_hessian(const PathFunction& phi, const Vec2& p_map);

}  // namespace rb5
