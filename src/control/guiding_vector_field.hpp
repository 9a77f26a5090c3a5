// The guiding vector field of Eq. 4:  Delta phi(p) = s E grad phi(p) - k_e phi(p) grad phi(p),
// with E = [[0, 1], [-1, 0]] (the 90-degree clockwise rotation; the paper prints [[1,0],[0,-1]], a
// typo, see SPEC) and s = +1 or -1 choosing the direction of travel along the zero level set.
// Points and vectors are in the map frame.
#pragma once

#include "path/path_function.hpp"

namespace rb5 {

/// E of Eq. 4.
inline Mat2 gvf_rotation() {
  Mat2 e;
  e << 0.0, 1.0, -1.0, 0.0;
  return e;
}

/// Delta phi(p) of Eq. 4 [m^-0 per unit of phi; the direction is what matters].
Vec2 guiding_vector(const PathFunction& phi, const Vec2& p_map, double direction_sign, double k_e);

/// d(Delta phi)/dp: the field's Jacobian, s E H - k_e (grad grad^T + phi H) (for the feed-forward).
Mat2 guiding_vector_jacobian(const PathFunction& phi, const Vec2& p_map, double direction_sign,
                             double k_e);

/// The s of Eq. 4 that makes the tangential part E grad phi point along `heading_map` at
/// `p_map` (+1 or -1; +1 when they are perpendicular).
double choose_direction_sign(const PathFunction& phi, const Vec2& p_map, const Vec2& heading_map);

}  // namespace rb5
