// Perception on real depth frames from ../shared/data/clouds (skipped when the folder is
// absent). The camera poses are not recorded with these frames: each test states the pose it
// assumes and why.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "io/depth_png.hpp"
#include "io/pcd.hpp"
#include "io/realsense_intrinsics.hpp"
#include "perception/depth_to_cloud.hpp"
#include "scene_fixture.hpp"

namespace rb5 {
namespace {

namespace fs = std::filesystem;
using testing::bins_off_reference;
using testing::expect_well_formed;
using testing::reference_profile;

const fs::path kClouds = fs::path(RB5_SHARED_DATA_DIR) / "clouds";

#define RB5_REQUIRE_FILE(path)                                                           \
  if (!fs::exists(path)) {                                                               \
    GTEST_SKIP() << "shared data not found: " << (path) << " (set RB5_SHARED_DATA_DIR)"; \
  }

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The D435 frame: a wall with a whiteboard about 1.5 m away (median depth 1.47 m), something
// nearer on the right. Assumed pose: level (pitch 0), 1.2 m above the floor. Why: the depth of
// each column is nearly constant from the top row to the bottom row (vertical surfaces seen
// by a level camera; a pitched camera would see them as a depth gradient), and neither floor nor
// ceiling is in view, which with the 63 deg vertical FOV and the wall at 1.5-1.8 m needs the
// camera more than about 1.05 m above the floor: a hand-held or tripod shot.
TEST(PerceptionRealData, RealSenseD435OfficeWall) {
  const fs::path dir = kClouds / "realsense_d435_office_wall";
  RB5_REQUIRE_FILE(dir / "depth_0.png");
  const io::DepthStreamInfo info = io::load_realsense_intrinsics(dir / "intrinsics.json");
  CameraConfig camera;
  camera.intrinsics = info.intrinsics;
  camera.depth_scale_m = info.depth_unit_m;
  camera.extrinsics.z_m = 1.2;
  camera.extrinsics.pitch_down_rad = 0.0;
  const PerceptionConfig config;
  const RobotConfig robot;
  Perception perception(config, camera, robot);

  for (const char* name : {"depth_0.png", "depth_1.png"}) {
    SCOPED_TRACE(name);
    const io::DepthImage image = io::load_depth_png(dir / name);
    const DepthImageView view = image.view(camera.intrinsics, info.depth_unit_m);
    const Scan& s = perception.update(view);
    expect_well_formed(s, config.cluster_epsilon_m);
    EXPECT_GT(s.valid_points, s.input_points * 9 / 10);  // 93 % of the pixels are valid

    // The free-space profile agrees with a brute-force computation on the same pixels.
    std::vector<float> xyz;
    depth_to_cloud(view, xyz);
    const std::vector<double> ref =
        reference_profile(xyz, camera, s.free_space, perception.band_min_height_m(),
                          perception.band_max_height_m(), config.range_limit_m);
    EXPECT_LE(bins_off_reference(s.free_space, ref, 0.05), s.free_space.size() / 100);

    // The obstacle is at the right distance: the wall/whiteboard straight ahead. Independent
    // truth: the in-band depth of the centre columns, read from the pixels.
    std::vector<double> centre_depths;
    for (int v = 0; v < image.height_px; ++v) {
      for (int u = 316; u <= 346; ++u) {  // cx = 331.4
        const std::uint16_t d = image.depth[static_cast<std::size_t>(v * image.width_px + u)];
        const double height =
            1.2 - (v - camera.intrinsics.cy_px) / camera.intrinsics.fy_px * d * info.depth_unit_m;
        if (d > 0 && height >= 0.19 && height <= 1.3)
          centre_depths.push_back(d * info.depth_unit_m);
      }
    }
    ASSERT_GT(centre_depths.size(), 1000U);
    std::sort(centre_depths.begin(), centre_depths.end());
    const double nearest_centre_m = centre_depths[centre_depths.size() / 100];  // 1st percentile
    const std::size_t ahead = static_cast<std::size_t>(
        std::floor((0.0 - s.free_space.bearing_min_rad) / s.free_space.bearing_step_rad));
    EXPECT_TRUE(s.free_space.observed[ahead]);
    EXPECT_NEAR(s.free_space.range_m[ahead], nearest_centre_m, 0.05);
    EXPECT_GT(s.free_space.range_m[ahead], 1.2);
    EXPECT_LT(s.free_space.range_m[ahead], 1.9);
    // Most of the view is the wall at about 1.5 m.
    std::vector<double> observed;
    for (std::size_t k = 0; k < s.free_space.size(); ++k) {
      if (s.free_space.observed[k]) observed.push_back(s.free_space.range_m[k]);
    }
    ASSERT_GT(observed.size(), s.free_space.size() * 3 / 4);
    EXPECT_NEAR(median(observed), 1.47, 0.25);
    // No gap through it: every observed bearing is blocked well before the range limit.
    EXPECT_LT(*std::max_element(observed.begin(), observed.end()), 2.2);
    EXPECT_TRUE(s.negative_obstacles.empty());
    EXPECT_LT(s.nearest_ahead_m, 1.5);
  }
}

// PCL's OpenNI grabber frames: a carpet with a laptop and a box, seen from above. Assumed pose
// (fitted to the bottom 100 rows, residual 2 cm): pitched 36 deg down, 0.65 m above the
// carpet. The carpet must come out as floor (dropped, no negative obstacle anywhere).
TEST(PerceptionRealData, OpenNiGrabberFramesOnCarpet) {
  const fs::path dir = kClouds / "pcl_openni_grabber_frames";
  RB5_REQUIRE_FILE(dir);
  CameraConfig camera;
  camera.intrinsics = {640, 480, 525.0, 525.0, 320.0, 240.0};  // the frames' XML
  camera.extrinsics.z_m = 0.65;
  camera.extrinsics.pitch_down_rad = deg_to_rad(36.0);
  const PerceptionConfig config;
  Perception perception(config, camera, RobotConfig{});
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcd") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const io::PointCloudXyz cloud = io::load_pcd(entry.path());
    ASSERT_EQ(cloud.width, 640U);
    ASSERT_EQ(cloud.height, 480U);
    const Scan& s = perception.update(cloud.view());
    ++frames;
    expect_well_formed(s, config.cluster_epsilon_m);
    EXPECT_GT(s.valid_points, s.input_points / 2);
    EXPECT_TRUE(s.negative_obstacles.empty()) << "the carpet is seen where it should be";
    const std::vector<double> ref =
        reference_profile(cloud.xyz, camera, s.free_space, perception.band_min_height_m(),
                          perception.band_max_height_m(), config.range_limit_m);
    EXPECT_LE(bins_off_reference(s.free_space, ref, 0.05), s.free_space.size() / 100);
  }
  EXPECT_EQ(frames, 3);
}

// The same real frame as packed xyz (its own de-interleave) and as xyz + pad (the plain loop):
// the same Scan.
TEST(PerceptionRealData, CloudLayoutsGiveTheSameScan) {
  const fs::path dir = kClouds / "pcl_openni_grabber_frames";
  RB5_REQUIRE_FILE(dir);
  CameraConfig camera;
  camera.intrinsics = {640, 480, 525.0, 525.0, 320.0, 240.0};
  camera.extrinsics.z_m = 0.65;
  camera.extrinsics.pitch_down_rad = deg_to_rad(36.0);
  Perception perception(PerceptionConfig{}, camera, RobotConfig{});
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".pcd") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const io::PointCloudXyz cloud = io::load_pcd(entry.path());
    const PointCloudView packed = cloud.view();
    ASSERT_EQ(packed.stride_floats, 3U);
    const Scan a = perception.update(packed);
    EXPECT_FALSE(a.points.empty());
    const std::vector<float> xyz4 = testing::with_stride(cloud.xyz, 4);
    testing::expect_same_scan(a, perception.update(PointCloudView{xyz4.data(), cloud.size(), 4}));
    ++frames;
  }
  EXPECT_EQ(frames, 3);
}

// PCL's office1.pcd (binary_compressed): an office seen by a Kinect-class camera, mostly 2-5 m
// away. Assumed pose: level (walls are vertical in the cloud), 1.4 m high: the lowest points,
// the floor far ahead, are 1.41 m below the optical centre (99th percentile of y). With a
// wrong height the floor would come out as a drop: the test checks it does not.
TEST(PerceptionRealData, PclOffice1) {
  const fs::path file = kClouds / "pcl_office1" / "office1.pcd";
  RB5_REQUIRE_FILE(file);
  const io::PointCloudXyz cloud = io::load_pcd(file);
  ASSERT_EQ(cloud.size(), 640U * 480U);
  CameraConfig camera;
  camera.intrinsics = {640, 480, 525.0, 525.0, 319.5, 239.5};
  camera.extrinsics.z_m = 1.4;
  camera.extrinsics.pitch_down_rad = 0.0;
  const PerceptionConfig config;
  Perception perception(config, camera, RobotConfig{});
  const Scan& s = perception.update(cloud.view());
  expect_well_formed(s, config.cluster_epsilon_m);
  EXPECT_GT(s.valid_points, 1000U);
  EXPECT_TRUE(s.negative_obstacles.empty());
  EXPECT_FALSE(s.obstacles.empty());
  const std::vector<double> ref =
      reference_profile(cloud.xyz, camera, s.free_space, perception.band_min_height_m(),
                        perception.band_max_height_m(), config.range_limit_m);
  EXPECT_LE(bins_off_reference(s.free_space, ref, 0.05), s.free_space.size() / 100);
}

// The TUM RGB-D desk frame (Kinect v1, 5000 units/m, fx = fy = 525, cx = 319.5, cy = 239.5).
// Pose unknown: assumed level, 1.0 m high.
TEST(PerceptionRealData, TumDepthPng) {
  const fs::path file = kClouds / "tum_rgbd_sample" / "TUM_depth.png";
  RB5_REQUIRE_FILE(file);
  const io::DepthImage image = io::load_depth_png(file);
  ASSERT_EQ(image.width_px, 640);
  ASSERT_EQ(image.height_px, 480);
  CameraConfig camera;
  camera.intrinsics = {640, 480, 525.0, 525.0, 319.5, 239.5};
  camera.depth_scale_m = 1.0 / 5000.0;
  camera.extrinsics.z_m = 1.0;
  camera.extrinsics.pitch_down_rad = 0.0;
  const PerceptionConfig config;
  Perception perception(config, camera, RobotConfig{});
  const DepthImageView view = image.view(camera.intrinsics, camera.depth_scale_m);
  const Scan& s = perception.update(view);
  expect_well_formed(s, config.cluster_epsilon_m);
  EXPECT_GT(s.valid_points, s.input_points / 2);
  EXPECT_FALSE(s.obstacles.empty());
  std::vector<float> xyz;
  depth_to_cloud(view, xyz);
  const std::vector<double> ref =
      reference_profile(xyz, camera, s.free_space, perception.band_min_height_m(),
                        perception.band_max_height_m(), config.range_limit_m);
  EXPECT_LE(bins_off_reference(s.free_space, ref, 0.05), s.free_space.size() / 100);
}

}  // namespace
}  // namespace rb5
