#include "perception/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace rb5 {
namespace {

// Ray parameter where origin + t * dir enters the box, or +inf (slab method).
double hit_box(const SyntheticBox& box, const Vec3& origin, const Vec3& dir) {
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(dir[i]) < 1e-12) {
      if (origin[i] < box.min_base[i] || origin[i] > box.max_base[i]) {
        return std::numeric_limits<double>::infinity();
      }
      continue;
    }
    double t0 = (box.min_base[i] - origin[i]) / dir[i];
    double t1 = (box.max_base[i] - origin[i]) / dir[i];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  if (t_near > t_far || t_far <= 0.0) return std::numeric_limits<double>::infinity();
  return t_near > 0.0 ? t_near : std::numeric_limits<double>::infinity();
}

}  // namespace

SyntheticScene SyntheticScene::corridor(double half_width_m, double length_m,
                                        double wall_height_m) {
  SyntheticScene s;
  s.boxes.push_back({{0.0, half_width_m, 0.0}, {length_m, half_width_m + 0.1, wall_height_m}});
  s.boxes.push_back({{0.0, -half_width_m - 0.1, 0.0}, {length_m, -half_width_m, wall_height_m}});
  return s;
}

void render_depth(const SyntheticScene& scene, const CameraConfig& camera,
                  std::vector<std::uint16_t>& depth, double noise_fraction, unsigned seed) {
  const CameraIntrinsics& in = camera.intrinsics;
  const CameraExtrinsics& e = camera.extrinsics;
  const auto w = static_cast<std::size_t>(std::max(in.width_px, 0));
  const auto h = static_cast<std::size_t>(std::max(in.height_px, 0));
  depth.assign(w * h, 0);
  // Optical -> base_link, the same convention as Perception: body = (z_o, -x_o, -y_o), pitched
  // nose-down about y, then yawed about z.
  const double cp = std::cos(e.pitch_down_rad), sp = std::sin(e.pitch_down_rad);
  const double cy = std::cos(e.yaw_rad), sy = std::sin(e.yaw_rad);
  Eigen::Matrix3d optical_to_ground;
  optical_to_ground << 0.0, -sp, cp, -1.0, 0.0, 0.0, 0.0, -cp, -sp;
  Eigen::Matrix3d yaw;
  yaw << cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d rot = yaw * optical_to_ground;
  const Vec3 origin(e.x_m, e.y_m, e.z_m);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);

  for (std::size_t v = 0; v < h; ++v) {
    for (std::size_t u = 0; u < w; ++u) {
      // Direction with z_optical = 1, so the ray parameter is the depth.
      const Vec3 dir = rot * Vec3((static_cast<double>(u) - in.cx_px) / in.fx_px,
                                  (static_cast<double>(v) - in.cy_px) / in.fy_px, 1.0);
      double t = std::numeric_limits<double>::infinity();
      if (scene.floor && dir.z() < 0.0) {
        const double t0 = -origin.z() / dir.z();
        const double x0 = origin.x() + t0 * dir.x();
        t = x0 < scene.drop_start_x_m ? t0 : (-scene.drop_depth_m - origin.z()) / dir.z();
      }
      for (const SyntheticBox& b : scene.boxes) t = std::min(t, hit_box(b, origin, dir));
      if (!std::isfinite(t)) continue;
      if (noise_fraction > 0.0) t *= 1.0 + noise_fraction * noise(rng);
      if (t < camera.min_range_m || t > camera.max_range_m) continue;
      const double units = std::round(t / camera.depth_scale_m);
      if (units >= 1.0 && units <= 65535.0) depth[v * w + u] = static_cast<std::uint16_t>(units);
    }
  }
}

DepthImageView depth_view(const std::vector<std::uint16_t>& depth, const CameraConfig& camera) {
  DepthImageView view;
  view.data = depth.data();
  view.width_px = camera.intrinsics.width_px;
  view.height_px = camera.intrinsics.height_px;
  view.row_stride_px = static_cast<std::size_t>(camera.intrinsics.width_px);
  view.depth_scale_m = camera.depth_scale_m;
  view.intrinsics = camera.intrinsics;
  return view;
}

}  // namespace rb5
