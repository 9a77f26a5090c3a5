// Helpers shared by the perception tests: render a synthetic scene and run perception on it.
#pragma once

#include <cstdint>
#include <vector>

#include "perception/perception.hpp"
#include "perception/synthetic_scene.hpp"

namespace rb5::testing {

/// Renders `scene` with `camera` and returns perception's scan of it (the buffer is kept in
/// `depth`, the Perception object in `perception`).
struct SceneRun {
  CameraConfig camera;
  RobotConfig robot;
  PerceptionConfig config;
  std::vector<std::uint16_t> depth;

  const Scan& run(Perception& perception, const SyntheticScene& scene, double noise = 0.0) {
    render_depth(scene, camera, depth, noise, 7);
    return perception.update(depth_view(depth, camera));
  }
};

inline SyntheticBox box(double x0, double x1, double y0, double y1, double z0, double z1) {
  return SyntheticBox{Vec3(x0, y0, z0), Vec3(x1, y1, z1)};
}

}  // namespace rb5::testing
