// Analytic depth frames of simple scenes (a floor, drops, axis-aligned boxes) as a pinhole depth
// camera sees them: ground truth for perception's tests, its benchmark and demos. Not a
// simulator: no noise model beyond optional seeded Gaussian depth noise, no reflectance.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "perception/sensor_frame.hpp"

namespace rb5 {

/// An axis-aligned solid box in base_link [m].
struct SyntheticBox {
  Vec3 min_base = Vec3::Zero();
  Vec3 max_base = Vec3::Zero();
};

struct SyntheticScene {
  bool floor = true;  ///< the ground plane z = 0 in base_link
  /// Beyond x_base >= drop_start_x_m (when finite) the floor is drop_depth_m lower: a ledge or
  /// stairs down, straight across.
  double drop_start_x_m = 1e9;
  double drop_depth_m = 1.0;
  std::vector<SyntheticBox> boxes;

  /// A corridor along base_link x: walls of the given height, thickness 0.1 m, inner faces at
  /// y = +-half_width_m, from x = 0 to length_m.
  static SyntheticScene corridor(double half_width_m, double length_m, double wall_height_m);
};

/// Renders `scene` into `depth` (resized to width * height of camera.intrinsics; uint16 units of
/// camera.depth_scale_m). Depth is along the optical axis (z_optical), 0 where nothing is hit
/// within [camera.min_range_m, camera.max_range_m]. With noise_fraction > 0, each depth gets
/// seeded Gaussian noise of that relative standard deviation (D435: about 0.02 at 2 m).
void render_depth(const SyntheticScene& scene, const CameraConfig& camera,
                  std::vector<std::uint16_t>& depth, double noise_fraction = 0.0,
                  unsigned seed = 1);

/// A view of a rendered buffer with the camera's intrinsics and depth scale.
DepthImageView depth_view(const std::vector<std::uint16_t>& depth, const CameraConfig& camera);

}  // namespace rb5
