// The simulated D435: geometry against an independent ray-plane computation, noise statistics,
// dropouts, minimum range, floor rows and obstacle heights.
#include "sim/depth_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_scenes.hpp"

namespace rb5::sim {
namespace {

using testing::add_box;
using testing::empty_grid;

// The ray of pixel (u, v) in base_link (x forward, y left, z up) for a camera pitched down by p:
// optical z -> (cos p, 0, -sin p), optical x (right) -> (0, -1, 0), optical y (down) ->
// (-sin p, 0, -cos p).
Vec3 pixel_ray_base(const CameraConfig& cam, double u, double v) {
  const double p = cam.extrinsics.pitch_down_rad;
  const Vec3 ox(0.0, -1.0, 0.0), oy(-std::sin(p), 0.0, -std::cos(p)),
      oz(std::cos(p), 0.0, -std::sin(p));
  const double x = (u - cam.intrinsics.cx_px) / cam.intrinsics.fx_px;
  const double y = (v - cam.intrinsics.cy_px) / cam.intrinsics.fy_px;
  return x * ox + y * oy + oz;  // optical z component 1: the ray parameter is the depth
}

// Expected depth [m] of pixel (u, v) seeing a wall face at base x = wall_x (height wall_h) or the
// floor; robot at the origin heading +x. 0 when neither is hit.
double expected_depth(const CameraConfig& cam, double u, double v, double wall_x, double wall_h) {
  const Vec3 d = pixel_ray_base(cam, u, v);
  const Vec3 c(cam.extrinsics.x_m, cam.extrinsics.y_m, cam.extrinsics.z_m);
  double t_floor = d.z() < 0.0 ? -c.z() / d.z() : 1e9;
  double t_wall = d.x() > 0.0 ? (wall_x - c.x()) / d.x() : 1e9;
  if (t_wall < t_floor && c.z() + t_wall * d.z() <= wall_h) return t_wall;
  return t_floor < 1e9 ? t_floor : 0.0;
}

TEST(DepthCamera, WallAndFloorDepthsMatchTheGeometry) {
  HeightGrid g = empty_grid(-1.0, -6.0, 8.0, 6.0);
  add_box(g, 3.0, -6.0, 3.2, 6.0, 2.5);  // wall face at x = 3.0 m
  const CameraConfig cam;
  DepthCamera camera(cam, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
  ASSERT_EQ(view.width_px, 640);
  ASSERT_EQ(view.height_px, 480);
  int checked = 0, wall_pixels = 0, floor_pixels = 0;
  for (int v = 0; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 9) {
      const double want = expected_depth(cam, u, v, 3.0, 2.5);
      const double got = view.data[v * 640 + u] * view.depth_scale_m;
      if (want < cam.min_range_m || want > 10.0) {
        EXPECT_EQ(view.data[v * 640 + u], 0) << u << "," << v;
        continue;
      }
      // 1 mm quantisation + the 0.1 deg bearing bins (<= 3 mm at this range).
      EXPECT_NEAR(got, want, 0.004 + 0.001 * want) << "pixel " << u << "," << v;
      const Vec3 d = pixel_ray_base(cam, u, v);
      (std::abs(cam.extrinsics.z_m + want * d.z()) < 1e-6 ? floor_pixels : wall_pixels)++;
      ++checked;
    }
  }
  EXPECT_GT(wall_pixels, 1000);
  EXPECT_GT(floor_pixels, 500);
  EXPECT_GT(checked, 3000);
}

TEST(DepthCamera, FloorRowsAreWhereThePitchPutsThem) {
  const HeightGrid g = empty_grid(-1.0, -20.0, 30.0, 20.0);
  const CameraConfig cam;
  DepthCamera camera(cam, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
  // The optical axis (centre row) meets the floor at 0.45 / tan(13 deg) = 1.95 m horizontally:
  // depth along the axis 0.45 / sin(13 deg) = 2.00 m.
  const int cu = 320, cv = 240;
  EXPECT_NEAR(view.data[cv * 640 + cu] * 0.001, 0.45 / std::sin(deg_to_rad(13.0)), 0.015);
  EXPECT_NEAR(view.data[cv * 640 + cu] * 0.001, expected_depth(cam, cu, cv, 1e9, 0.0), 0.002);
  // Rows above the horizon (v < cy - fy tan 13 deg = 139.6) see nothing: no return.
  EXPECT_EQ(view.data[130 * 640 + cu], 0);
  EXPECT_GT(view.data[175 * 640 + cu], 0);  // floor at about 5.7 m
  // The bottom row sees the floor closest: 0.45 / tan(13 + 29 deg) = 0.50 m ahead of the camera.
  const double bottom = view.data[479 * 640 + cu] * 0.001;
  EXPECT_NEAR(bottom, expected_depth(cam, cu, 479, 1e9, 0.0), 0.003);
  EXPECT_LT(bottom, 0.7);
}

TEST(DepthCamera, NoiseGrowsWithTheSquareOfDistanceAndStaysUnderTwoPercentAtTwoMetres) {
  HeightGrid g = empty_grid(-1.0, -6.0, 8.0, 6.0);
  add_box(g, 2.25, -6.0, 2.45, 6.0, 2.5);  // 2.0 m from the camera
  const CameraConfig cam;
  DepthNoiseConfig noise;
  DepthCamera camera(cam, noise, 42);
  double sum = 0.0, sum2 = 0.0, norm2 = 0.0;
  long valid = 0, expected_valid = 0, dropped = 0;
  for (int frame = 0; frame < 3; ++frame) {
    const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
    for (int v = 100; v < 180; ++v) {  // around the horizon: the wall, about 2.0-2.1 m deep
      for (int u = 200; u < 440; ++u) {
        const double want = expected_depth(cam, u, v, 2.25, 2.5);
        if (want < 1.9 || want > 2.2) continue;
        ++expected_valid;
        const std::uint16_t raw = view.data[v * 640 + u];
        if (raw == 0) {
          ++dropped;
          continue;
        }
        const double rel = (raw * 0.001 - want) / want;
        sum += rel;
        sum2 += rel * rel;
        norm2 += std::pow((raw * 0.001 - want) / (want * want), 2);
        ++valid;
      }
    }
  }
  ASSERT_GT(valid, 20000);
  const double mean = sum / valid;
  const double rms = std::sqrt(sum2 / valid);
  EXPECT_LT(std::abs(mean), 0.002);
  // sigma = 0.0075 z^2 -> about 1.5 % of z at 2 m (D435: under 2 %).
  EXPECT_NEAR(std::sqrt(norm2 / valid), noise.depth_rms_per_m2, 0.05 * noise.depth_rms_per_m2);
  EXPECT_LT(rms, 0.02);
  EXPECT_GT(rms, 0.01);
  const double drop_rate = static_cast<double>(dropped) / static_cast<double>(expected_valid);
  EXPECT_NEAR(drop_rate, noise.dropout_probability, 0.005);

  // Four times farther away: the error / z^2 is the same (16 times the absolute error).
  HeightGrid far = empty_grid(-1.0, -12.0, 12.0, 12.0);
  add_box(far, 8.25, -12.0, 8.45, 12.0, 2.5);  // 8 m
  DepthCamera far_camera(cam, noise, 43);
  const DepthImageView fv = far_camera.render(far, Pose2{0.0, 0.0, 0.0});
  double far2 = 0.0;
  long far_n = 0;
  for (int v = 130; v < 150; ++v) {
    for (int u = 200; u < 440; ++u) {
      const double want = expected_depth(cam, u, v, 8.25, 2.5);
      if (want < 7.5 || want > 8.5 || fv.data[v * 640 + u] == 0) continue;
      far2 += std::pow((fv.data[v * 640 + u] * 0.001 - want) / (want * want), 2);
      ++far_n;
    }
  }
  ASSERT_GT(far_n, 1000);
  EXPECT_NEAR(std::sqrt(far2 / far_n), noise.depth_rms_per_m2, 0.1 * noise.depth_rms_per_m2);
}

// The noise is counter-based (a hash of seed, frame and pixel): the same seed gives the same
// frames, every frame gets fresh noise, and neither consecutive frames nor neighbouring pixels
// share it (a hash without the frame, or with a weak pixel mix, would fail here).
TEST(DepthCamera, NoiseIsTheSameForTheSameSeedFreshEachFrameAndUncorrelated) {
  HeightGrid g = empty_grid(-1.0, -6.0, 8.0, 6.0);
  add_box(g, 2.25, -6.0, 2.45, 6.0, 2.5);
  const CameraConfig cam;
  DepthCamera clean(cam, DepthNoiseConfig{}, 1);
  clean.set_noise_enabled(false);
  clean.render(g, Pose2{});
  const std::vector<std::uint16_t> truth = clean.buffer();
  DepthCamera a(cam, DepthNoiseConfig{}, 9), b(cam, DepthNoiseConfig{}, 9),
      other(cam, DepthNoiseConfig{}, 10);
  a.render(g, Pose2{});
  const std::vector<std::uint16_t> a1 = a.buffer();
  b.render(g, Pose2{});
  EXPECT_EQ(a1, b.buffer());
  other.render(g, Pose2{});
  EXPECT_NE(a1, other.buffer());
  a.render(g, Pose2{});
  const std::vector<std::uint16_t> a2 = a.buffer();
  // Noise of each pixel seeing the wall (about 2 m: sigma 3 cm, 30 depth units).
  double s11 = 0, s22 = 0, s12 = 0, sn = 0, snn = 0;
  long n = 0, same = 0, pairs = 0;
  for (int v = 100; v < 180; ++v) {
    for (int u = 200; u < 440; ++u) {
      const std::size_t i = static_cast<std::size_t>(v * 640 + u);
      if (truth[i] < 1900 || truth[i] > 2200 || a1[i] == 0 || a2[i] == 0) continue;
      const double e1 = a1[i] - static_cast<double>(truth[i]),
                   e2 = a2[i] - static_cast<double>(truth[i]);
      s11 += e1 * e1;
      s22 += e2 * e2;
      s12 += e1 * e2;
      same += a1[i] == a2[i] ? 1 : 0;
      ++n;
      if (a1[i + 1] != 0 && truth[i + 1] >= 1900 && truth[i + 1] <= 2200) {
        const double e_next = a1[i + 1] - static_cast<double>(truth[i + 1]);
        sn += e1 * e_next;
        snn += e_next * e_next;
        ++pairs;
      }
    }
  }
  ASSERT_GT(n, 15000);
  ASSERT_GT(pairs, 15000);
  EXPECT_LT(static_cast<double>(same) / static_cast<double>(n), 0.05);
  EXPECT_LT(std::abs(s12 / std::sqrt(s11 * s22)), 0.03);  // frame to frame
  EXPECT_LT(std::abs(sn / std::sqrt(s11 * snn)), 0.03);   // pixel to its right neighbour
}

TEST(DepthCamera, CloserThanTheMinimumRangeIsInvalid) {
  HeightGrid g = empty_grid(-1.0, -6.0, 8.0, 6.0);
  add_box(g, 0.45, -6.0, 0.65, 6.0, 2.5);  // 0.2 m in front of the camera
  DepthCamera camera(CameraConfig{}, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
  for (int v = 0; v < 480; v += 10) EXPECT_EQ(view.data[v * 640 + 320], 0) << "row " << v;
}

// A wall beyond the sensor's reach gives no stereo match: invalid in every frame, however the
// distance-squared noise falls (at 15 m its sigma would be 1.7 m: a -8 sigma draw would come back
// as a phantom return in front of the camera).
TEST(DepthCamera, BeyondTheMaximumRangeIsInvalidEvenWithNoise) {
  // Wide enough that the map's sides (walls beyond the edge) are beyond the reach too.
  HeightGrid g = empty_grid(-1.0, -12.0, 20.0, 12.0);
  add_box(g, 15.0, -12.0, 15.5, 12.0, 2.5);
  const DepthNoiseConfig noise;
  ASSERT_LT(noise.max_range_m, 14.0);
  DepthCamera camera(CameraConfig{}, noise, 5);
  for (int frame = 0; frame < 20; ++frame) {
    const DepthImageView view = camera.render(g, Pose2{0.0, 0.0, 0.0});
    // Rows above the horizon see only the far wall.
    for (int v = 0; v < 130; ++v) {
      for (int u = 0; u < 640; ++u) {
        ASSERT_EQ(view.data[v * 640 + u], 0) << "pixel (" << u << ", " << v << ")";
      }
    }
  }
}

TEST(DepthCamera, ObstacleHeightsDecideWhatIsSeen) {
  const CameraConfig cam;
  HeightGrid flat = empty_grid(-1.0, -6.0, 8.0, 6.0);
  HeightGrid low = flat, tall = flat;
  add_box(low, 2.0, -0.5, 2.4, 0.5, 0.1);   // a 0.1 m step: its top is seen before the floor
  add_box(tall, 2.0, -0.5, 2.4, 0.5, 0.5);  // a 0.5 m box: its face is seen at 2.0 m
  DepthCamera camera(cam, DepthNoiseConfig{}, 1);
  camera.set_noise_enabled(false);
  const auto depth_at = [&](const HeightGrid& g, int u, int v) {
    return camera.render(g, Pose2{0.0, 0.0, 0.0}).data[v * 640 + u] * 0.001;
  };
  // Row 260 meets the floor 1.85 m ahead of the robot, before the box: unchanged.
  EXPECT_NEAR(depth_at(low, 320, 260), depth_at(flat, 320, 260), 0.002);
  EXPECT_NEAR(depth_at(tall, 320, 260), depth_at(flat, 320, 260), 0.002);
  // A pixel meeting the floor at about 2.3 m: with the low box, its top at 0.1 m is nearer.
  const int v = 225;
  const double floor_depth = depth_at(flat, 320, v);
  const double low_depth = depth_at(low, 320, v);
  const double tall_depth = depth_at(tall, 320, v);
  EXPECT_LT(low_depth, floor_depth - 0.05);
  EXPECT_LT(tall_depth, low_depth);
  const Vec3 d = pixel_ray_base(cam, 320, v);
  EXPECT_NEAR(tall_depth, (2.0 - cam.extrinsics.x_m) / d.x(), 0.004);
  EXPECT_NEAR(low_depth, (0.1 - cam.extrinsics.z_m) / d.z(), 0.004);
}

}  // namespace
}  // namespace rb5::sim
