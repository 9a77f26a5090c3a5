// The camera's geometry row on a hand-made bin, pixel by pixel (faces, tops, the floor, range).
#include "sim/depth_geometry.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace rb5::sim {
namespace {

constexpr float kCameraZ = 0.3f;

struct Frame {
  std::vector<DepthBinCast> bins;
  std::vector<DepthRun> runs;
  std::vector<std::uint16_t> pixel_bin;
  std::vector<float> slope, depth_per_m;
};

GeometryRow row_of(const Frame& f, float max_range_m) {
  GeometryRow row;
  row.pixel_bin = f.pixel_bin.data();
  row.pixel_slope = f.slope.data();
  row.pixel_depth_per_m = f.depth_per_m.data();
  row.bins = f.bins.data();
  row.runs = f.runs.data();
  row.camera_z_m = kCameraZ;
  row.max_range_m = max_range_m;
  return row;
}

// The row kernel is the rule as DepthCamera applied it: a hand-made bin, pixel by pixel.
TEST(DepthGeometry, TheRowFollowsTheRule) {
  Frame f;
  // One bin: a 0.1 m step from 1 to 2 m, then a 2.5 m wall at 3 m; cast to 3 m.
  f.runs = {{1.0f, 2.0f, 0.1f}, {3.0f, 3.4e38f, 2.5f}};
  f.bins = {{0, 2, 3.0f}};
  const std::vector<float> slopes = {
      0.5f,    // up: over the step, into the wall's face at 3 m
      -0.15f,  // down: the floor at 2 m... the step's top at (0.1 - 0.3) / -0.15 = 1.33 m first
      -0.5f,   // steeply down: the floor at 0.6 m, before the step
      -0.25f,  // the step's face at 1 m: 0.3 - 0.25 = 0.05 <= 0.1
  };
  for (const float s : slopes) {
    f.pixel_bin.push_back(0);
    f.slope.push_back(s);
    f.depth_per_m.push_back(1.0f);
  }
  std::vector<float> z(slopes.size());
  true_depth_row(row_of(f, 10.0f), z.data(), z.size());
  EXPECT_FLOAT_EQ(z[0], 3.0f);
  EXPECT_FLOAT_EQ(z[1], (0.1f - kCameraZ) / -0.15f);
  EXPECT_FLOAT_EQ(z[2], kCameraZ / 0.5f);
  EXPECT_FLOAT_EQ(z[3], 1.0f);
  // Beyond the maximum range: no return.
  true_depth_row(row_of(f, 2.0f), z.data(), z.size());
  EXPECT_EQ(z[0], 0.0f);
  EXPECT_FLOAT_EQ(z[3], 1.0f);
}

}  // namespace
}  // namespace rb5::sim
