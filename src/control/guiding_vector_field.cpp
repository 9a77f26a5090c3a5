// The guiding vector field of Eq. 4 (Garcia de Marina et al. 2017, with the SPEC's E).
#include "control/guiding_vector_field.hpp"

namespace rb5 {

Vec2 guiding_vector(const PathFunction& phi, const Vec2& p_map, double direction_sign, double k_e) {
  const Vec2 g = path_gradient(phi, p_map);
  // Eq. 4: Delta phi = s E grad phi - k_e phi grad phi.
  return direction_sign * (gvf_rotation() * g) - k_e * path_value(phi, p_map) * g;
}

Mat2 guiding_vector_jacobian(const PathFunction& phi, const Vec2& p_map, double direction_sign,
                             double k_e) {
  const Vec2 g = path_gradient(phi, p_map);
  const Mat2 h = path_hessian(phi, p_map);
  return direction_sign * gvf_rotation() * h -
         k_e * (g * g.transpose() + path_value(phi, p_map) * h);
}

double choose_direction_sign(const PathFunction& phi, const Vec2& p_map, const Vec2& heading_map) {
  const Vec2 tangent = gvf_rotation() * path_gradient(phi, p_map);
  return tangent.dot(heading_map) >= 0.0 ? 1.0 : -1.0;
}

}  // namespace rb5
