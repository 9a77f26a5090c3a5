// Perception's handling of bad and degenerate input: clear std::invalid_argument for malformed
// views, a blind scan (no exception) for empty or all-invalid frames.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "perception/depth_to_cloud.hpp"
#include "scene_fixture.hpp"

namespace rb5 {
namespace {

using ::testing::HasSubstr;

void expect_blind(const Scan& s) {
  EXPECT_EQ(s.valid_points, 0U);
  EXPECT_TRUE(s.points.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.negative_obstacles.empty());
  EXPECT_TRUE(std::isinf(s.nearest_ahead_m));
  ASSERT_GT(s.free_space.size(), 0U);
  for (std::size_t k = 0; k < s.free_space.size(); ++k) {
    EXPECT_FALSE(s.free_space.observed[k]) << "bin " << k << " is blind, not free";
  }
}

template <typename F>
void expect_invalid(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one saying \"" << text << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

class PerceptionInput : public ::testing::Test {
 protected:
  PerceptionInput() : perception_(PerceptionConfig{}, camera_, RobotConfig{}) {
    // A scene with obstacles first, so that a following blind frame must clear them.
    SyntheticScene scene = SyntheticScene::corridor(1.0, 10.0, 2.0);
    render_depth(scene, camera_, scene_depth_);
    zeros_.assign(scene_depth_.size(), 0);
  }
  DepthImageView view(const std::vector<std::uint16_t>& d) const { return depth_view(d, camera_); }

  CameraConfig camera_;
  Perception perception_;
  std::vector<std::uint16_t> scene_depth_, zeros_;
};

TEST_F(PerceptionInput, AllZeroDepthIsBlind) {
  ASSERT_FALSE(perception_.update(view(scene_depth_)).points.empty());
  const Scan& s = perception_.update(view(zeros_));
  expect_blind(s);
  EXPECT_EQ(s.input_points, 640U * 480U);
}

TEST_F(PerceptionInput, ZeroSizedDepthImageIsBlind) {
  perception_.update(view(scene_depth_));
  DepthImageView empty;
  empty.width_px = 0;
  empty.height_px = 0;
  expect_blind(perception_.update(empty));
}

TEST_F(PerceptionInput, EmptyAndAllInvalidCloudsAreBlind) {
  perception_.update(view(scene_depth_));
  expect_blind(perception_.update(PointCloudView{}));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> bad = {nan, 0.f, 1.f, 0.f, 0.f, 0.f, 0.f, inf, 2.f, 1.f, -inf, nan};
  PointCloudView cloud{bad.data(), 4, 3};
  const Scan& s = perception_.update(cloud);
  expect_blind(s);
  EXPECT_EQ(s.input_points, 4U);
}

TEST_F(PerceptionInput, PointsBehindTheCameraAreIgnored) {
  const std::vector<float> behind = {0.f, 0.f, -2.f, 0.f, 0.f, -1.f};
  expect_blind(perception_.update(PointCloudView{behind.data(), 2, 3}));
}

TEST_F(PerceptionInput, MalformedDepthViewsThrowClearErrors) {
  DepthImageView v = view(scene_depth_);
  v.data = nullptr;
  expect_invalid([&] { perception_.update(v); }, "data is null");
  v = view(scene_depth_);
  v.row_stride_px = 100;
  expect_invalid([&] { perception_.update(v); }, "row stride 100 px is less than its width 640");
  v = view(scene_depth_);
  v.width_px = 320;
  expect_invalid([&] { perception_.update(v); }, "320 x 480 px but its intrinsics say 640 x 480");
  v = view(scene_depth_);
  v.width_px = v.intrinsics.width_px = 320;
  expect_invalid([&] { perception_.update(v); }, "differ from the configured camera");
  v = view(scene_depth_);
  v.intrinsics.fx_px = 390.0;
  expect_invalid([&] { perception_.update(v); }, "differ from the configured camera");
  v = view(scene_depth_);
  v.intrinsics.cy_px = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { perception_.update(v); }, "cy_px is not finite");
  v = view(scene_depth_);
  v.depth_scale_m = 0.0;
  expect_invalid([&] { perception_.update(v); }, "depth_scale_m");
  v.depth_scale_m = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { perception_.update(v); }, "depth_scale_m");
  // After the errors the object still works.
  EXPECT_FALSE(perception_.update(view(scene_depth_)).obstacles.empty());
}

TEST_F(PerceptionInput, MalformedCloudViewsThrowClearErrors) {
  expect_invalid([&] { perception_.update(PointCloudView{nullptr, 10, 3}); }, "data is null");
  const std::vector<float> xyz(12, 1.0f);
  expect_invalid(
      [&] {
        perception_.update(PointCloudView{xyz.data(), 4, 2});
      },
      "stride_floats 2 is less than 3");
  expect_invalid(
      [&] {
        perception_.update(PointCloudView{xyz.data(), std::numeric_limits<std::size_t>::max(), 3});
      },
      "overflows");
}

TEST_F(PerceptionInput, PaddedRowsAndStridedCloudsAreRead) {
  // The same image with 16 pixels of padding per row.
  const std::size_t w = 640, h = 480, stride = w + 16;
  std::vector<std::uint16_t> padded(stride * h, 12345);
  for (std::size_t v = 0; v < h; ++v) {
    std::copy_n(scene_depth_.begin() + static_cast<std::ptrdiff_t>(v * w), w,
                padded.begin() + static_cast<std::ptrdiff_t>(v * stride));
  }
  const Scan a = perception_.update(view(scene_depth_));
  DepthImageView pv = view(padded);
  pv.row_stride_px = stride;
  const Scan& b = perception_.update(pv);
  EXPECT_EQ(a.valid_points, b.valid_points);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].point_base, b.points[i].point_base);
  }
  // xyz + padding float (stride 4), as librealsense/PCL PointXYZ lay it out.
  std::vector<float> xyz;
  depth_to_cloud(view(scene_depth_), xyz);
  std::vector<float> xyz4(xyz.size() / 3 * 4, -7.0f);
  for (std::size_t i = 0; i < xyz.size() / 3; ++i) std::copy_n(&xyz[3 * i], 3, &xyz4[4 * i]);
  const Scan c = perception_.update(PointCloudView{xyz.data(), xyz.size() / 3, 3});
  const Scan& d = perception_.update(PointCloudView{xyz4.data(), xyz4.size() / 4, 4});
  EXPECT_EQ(c.valid_points, d.valid_points);
  EXPECT_EQ(c.points.size(), d.points.size());
  EXPECT_EQ(c.obstacles.size(), d.obstacles.size());
}

// The packed xyz layout has its own de-interleave (four points at a time); strides 4 and 5 take
// the plain loop. All must give the same Scan, also for point counts that leave a tail and for
// data that does not start on a 16-byte boundary.
TEST_F(PerceptionInput, CloudLayoutsGiveTheSameScan) {
  std::vector<float> xyz;
  depth_to_cloud(view(scene_depth_), xyz);
  const std::vector<float> xyz4 = testing::with_stride(xyz, 4);
  const std::vector<float> xyz5 = testing::with_stride(xyz, 5);
  const std::size_t n = xyz.size() / 3;
  for (const std::size_t count : {n, n - 1, n - 3, n / 2 + 1, std::size_t{513}, std::size_t{7}}) {
    SCOPED_TRACE(count);
    const Scan a = perception_.update(PointCloudView{xyz.data(), count, 3});
    testing::expect_same_scan(a, perception_.update(PointCloudView{xyz4.data(), count, 4}));
    testing::expect_same_scan(a, perception_.update(PointCloudView{xyz5.data(), count, 5}));
  }
  // Starting one point in: the stride-3 loads are no longer 16-byte aligned.
  const Scan a = perception_.update(PointCloudView{xyz.data() + 3, n - 1, 3});
  testing::expect_same_scan(a, perception_.update(PointCloudView{xyz4.data() + 4, n - 1, 4}));
}

TEST(DepthToCloud, RejectsMalformedViews) {
  std::vector<float> xyz;
  DepthImageView v;
  v.width_px = 10;  // intrinsics say 640
  EXPECT_THROW(depth_to_cloud(v, xyz), std::invalid_argument);
  const std::vector<std::uint16_t> d(640 * 480, 1000);
  v = depth_view(d, CameraConfig{});
  v.depth_scale_m = -1.0;
  EXPECT_THROW(depth_to_cloud(v, xyz), std::invalid_argument);
  v = depth_view(d, CameraConfig{});
  const PointCloudView c = depth_to_cloud(v, xyz);
  ASSERT_EQ(c.point_count, 640U * 480U);
  // The centre pixel (319.5, 239.5 is between pixels): pixel (320, 240) at 1 m.
  const float* p = &xyz[3 * (240 * 640 + 320)];
  EXPECT_FLOAT_EQ(p[2], 1.0f);
  EXPECT_NEAR(p[0], 0.5 / 336.9, 1e-6);
  EXPECT_NEAR(p[1], 0.5 / 432.9, 1e-6);
}

}  // namespace
}  // namespace rb5
