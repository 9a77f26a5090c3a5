// Helpers shared by the perception tests: render a synthetic scene and run perception on it.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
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

// Structural invariants every scan must satisfy.
inline void expect_well_formed(const Scan& s, double eps) {
  for (std::size_t i = 1; i < s.points.size(); ++i) {
    EXPECT_LT(s.points[i - 1].bearing_rad, s.points[i].bearing_rad) << "points not by bearing";
  }
  std::size_t next = 0;
  for (const Obstacle& o : s.obstacles) {
    ASSERT_EQ(o.first_index, next) << "obstacles must partition the points in order";
    ASSERT_LE(o.first_index, o.last_index);
    ASSERT_LT(o.last_index, s.points.size());
    for (std::size_t i = o.first_index + 1; i <= o.last_index; ++i) {
      EXPECT_LT((s.points[i].point_base - s.points[i - 1].point_base).norm(), eps);
    }
    if (o.first_index > 0) {
      EXPECT_GE(
          (s.points[o.first_index].point_base - s.points[o.first_index - 1].point_base).norm(),
          eps);
    }
    EXPECT_EQ(o.right_vertex_base, s.points[o.first_index].point_base);
    EXPECT_EQ(o.left_vertex_base, s.points[o.last_index].point_base);
    for (std::size_t i = o.first_index; i <= o.last_index; ++i) {
      EXPECT_LE(o.nearest_range_m, s.points[i].range_m);
    }
    next = o.last_index + 1;
  }
  EXPECT_EQ(next, s.points.size());
  for (std::size_t k = 0; k < s.free_space.size(); ++k) {
    EXPECT_LE(s.free_space.range_m[k], s.range_limit_m + 1e-9);
    EXPECT_GE(s.free_space.range_m[k], 0.0);
  }
}

/// Per bin of `fs`, the farthest range (up to the limit) at which a point `height_m` above the
/// ground (the bottom of the height band) projects into the image, found by forward projection
/// (the opposite direction of Perception's own pixel-ray computation): 5 bearings across each
/// bin, ranges in 1 cm steps.
inline std::vector<double> reference_floor_range(const CameraConfig& camera,
                                                 const FreeSpaceProfile& fs, double range_limit_m,
                                                 double height_m) {
  const CameraExtrinsics& e = camera.extrinsics;
  const CameraIntrinsics& in = camera.intrinsics;
  const double c = std::cos(e.pitch_down_rad), s = std::sin(e.pitch_down_rad);
  std::vector<double> out(fs.size(), 0.0);
  for (std::size_t k = 0; k < fs.size(); ++k) {
    for (int j = 0; j < 5; ++j) {
      const double b = fs.bearing_min_rad +
                       (static_cast<double>(k) + (j + 0.5) / 5.0) * fs.bearing_step_rad - e.yaw_rad;
      for (double r = range_limit_m; r > out[k]; r -= 0.01) {
        const double xg = r * std::cos(b), yg = r * std::sin(b);
        const double dz = e.z_m - height_m;  // from the optical centre down to the point
        const double xo = -yg, yo = c * dz - s * xg, zo = s * dz + c * xg;
        if (zo <= 0.0) continue;
        const double u = in.fx_px * xo / zo + in.cx_px, v = in.fy_px * yo / zo + in.cy_px;
        if (u >= -0.5 && u <= in.width_px - 0.5 && v >= -0.5 && v <= in.height_px - 0.5) {
          out[k] = r;
          break;
        }
      }
    }
  }
  return out;
}

/// Brute-force reference for the free-space profile: per bin of `fs`, the smallest horizontal
/// range of a point of `xyz_optical` (3 floats per point) in the band and range limit, computed
/// in double precision with std::atan2, independently of Perception's look-up tables; a bin
/// without such a point gets its reference_floor_range().
inline std::vector<double> reference_profile(const std::vector<float>& xyz_optical,
                                             const CameraConfig& camera, const FreeSpaceProfile& fs,
                                             double band_min_m, double band_max_m,
                                             double range_limit_m) {
  const CameraExtrinsics& e = camera.extrinsics;
  std::vector<double> ref(fs.size(), std::numeric_limits<double>::infinity());
  const double c = std::cos(e.pitch_down_rad), s = std::sin(e.pitch_down_rad);
  for (std::size_t i = 0; i + 2 < xyz_optical.size(); i += 3) {
    const double xo = xyz_optical[i], yo = xyz_optical[i + 1], zo = xyz_optical[i + 2];
    if (!std::isfinite(xo) || !std::isfinite(yo) || !std::isfinite(zo) || zo <= 0.0) continue;
    const double xg = -s * yo + c * zo, yg = -xo, zg = e.z_m - c * yo - s * zo;
    const double range = std::hypot(xg, yg);
    if (range > range_limit_m || zg < band_min_m || zg > band_max_m) continue;
    const double b = e.yaw_rad + std::atan2(yg, xg);
    const double k = std::floor((b - fs.bearing_min_rad) / fs.bearing_step_rad);
    if (k < 0 || k >= static_cast<double>(fs.size())) continue;
    double& r = ref[static_cast<std::size_t>(k)];
    r = std::min(r, range);
  }
  const std::vector<double> floor = reference_floor_range(camera, fs, range_limit_m, band_min_m);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (std::isinf(ref[k])) ref[k] = floor[k];
  }
  return ref;
}

/// Bins where the scan's free range differs from the reference by more than tol_m.
inline std::size_t bins_off_reference(const FreeSpaceProfile& fs, const std::vector<double>& ref,
                                      double tol_m) {
  std::size_t off = 0;
  for (std::size_t k = 0; k < fs.size(); ++k) off += std::fabs(fs.range_m[k] - ref[k]) > tol_m;
  return off;
}

/// Exact equality of two scans (every field, bitwise on the doubles): for code paths that must
/// give the same result, such as the cloud layouts.
inline void expect_same_scan(const Scan& a, const Scan& b) {
  EXPECT_EQ(a.valid_points, b.valid_points);
  EXPECT_EQ(a.nearest_ahead_m, b.nearest_ahead_m);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].point_base, b.points[i].point_base) << "point " << i;
    EXPECT_EQ(a.points[i].bearing_rad, b.points[i].bearing_rad) << "point " << i;
    EXPECT_EQ(a.points[i].range_m, b.points[i].range_m) << "point " << i;
    EXPECT_EQ(a.points[i].from_negative_obstacle, b.points[i].from_negative_obstacle);
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].first_index, b.obstacles[i].first_index);
    EXPECT_EQ(a.obstacles[i].last_index, b.obstacles[i].last_index);
    EXPECT_EQ(a.obstacles[i].nearest_vertex_base, b.obstacles[i].nearest_vertex_base);
  }
  ASSERT_EQ(a.negative_obstacles.size(), b.negative_obstacles.size());
  for (std::size_t i = 0; i < a.negative_obstacles.size(); ++i) {
    EXPECT_EQ(a.negative_obstacles[i].range_m, b.negative_obstacles[i].range_m);
    EXPECT_EQ(a.negative_obstacles[i].bearing_min_rad, b.negative_obstacles[i].bearing_min_rad);
  }
  EXPECT_EQ(a.free_space.range_m, b.free_space.range_m);
  EXPECT_EQ(a.free_space.observed, b.free_space.observed);
}

/// `xyz` (stride 3) copied to stride `stride` (the extra floats are garbage the reader skips).
inline std::vector<float> with_stride(const std::vector<float>& xyz, std::size_t stride) {
  std::vector<float> out(xyz.size() / 3 * stride, -7.0F);
  for (std::size_t i = 0; i < xyz.size() / 3; ++i) {
    for (std::size_t c = 0; c < 3; ++c) out[stride * i + c] = xyz[3 * i + c];
  }
  return out;
}

}  // namespace rb5::testing
