// PerceptionConfig::validate and the constructor's checks of camera and robot values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "perception/perception.hpp"

namespace rb5 {
namespace {

using ::testing::HasSubstr;

// Runs `f`, expects std::invalid_argument whose message contains `field`.
template <typename F>
void expect_invalid(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr(field));
  }
}

TEST(PerceptionConfig, DefaultsAreTheSpecValues) {
  const PerceptionConfig c;
  EXPECT_DOUBLE_EQ(c.range_limit_m, 3.0);
  EXPECT_DOUBLE_EQ(c.cluster_epsilon_m, 0.15);
  const RobotConfig robot;
  Perception p(c, CameraConfig{}, robot);
  EXPECT_DOUBLE_EQ(p.band_min_height_m(), 0.19);
  EXPECT_DOUBLE_EQ(p.band_max_height_m(), 1.3);
  EXPECT_NO_THROW(c.validate());
}

TEST(PerceptionConfig, EachOutOfRangeFieldIsNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* field;
    void (*mutate)(PerceptionConfig&, double);
    double value;
  };
  const Case cases[] = {
      {"range_limit_m", [](PerceptionConfig& c, double v) { c.range_limit_m = v; }, 0.0},
      {"range_limit_m", [](PerceptionConfig& c, double v) { c.range_limit_m = v; }, nan},
      {"height_margin_m", [](PerceptionConfig& c, double v) { c.height_margin_m = v; }, -0.1},
      {"cluster_epsilon_m", [](PerceptionConfig& c, double v) { c.cluster_epsilon_m = v; }, 0.0},
      {"cluster_epsilon_m", [](PerceptionConfig& c, double v) { c.cluster_epsilon_m = v; },
       std::numeric_limits<double>::infinity()},
      {"bearing_resolution_rad",
       [](PerceptionConfig& c, double v) { c.bearing_resolution_rad = v; }, 1e-6},
      {"bearing_resolution_rad",
       [](PerceptionConfig& c, double v) { c.bearing_resolution_rad = v; }, 1.0},
      {"corridor_margin_m", [](PerceptionConfig& c, double v) { c.corridor_margin_m = v; }, nan},
      {"negative_obstacle_depth_m",
       [](PerceptionConfig& c, double v) { c.negative_obstacle_depth_m = v; }, 0.0},
      {"negative_obstacle_min_points",
       [](PerceptionConfig& c, double v) { c.negative_obstacle_min_points = static_cast<int>(v); },
       0.0},
  };
  for (const Case& k : cases) {
    PerceptionConfig c;
    k.mutate(c, k.value);
    expect_invalid([&] { c.validate(); }, std::string("perception.") + k.field);
    // The constructor validates too.
    expect_invalid([&] { Perception p(c, CameraConfig{}, RobotConfig{}); }, k.field);
  }
}

TEST(PerceptionConfig, BadCameraAndRobotValuesAreNamed) {
  {
    CameraConfig cam;
    cam.intrinsics.fx_px = std::numeric_limits<double>::quiet_NaN();
    expect_invalid([&] { Perception p(PerceptionConfig{}, cam, RobotConfig{}); }, "fx_px");
  }
  {
    CameraConfig cam;
    cam.intrinsics.width_px = 0;
    expect_invalid([&] { Perception p(PerceptionConfig{}, cam, RobotConfig{}); }, "size");
  }
  {
    CameraConfig cam;
    cam.extrinsics.z_m = -0.1;
    expect_invalid([&] { Perception p(PerceptionConfig{}, cam, RobotConfig{}); }, "z_m");
  }
  {
    CameraConfig cam;
    cam.extrinsics.pitch_down_rad = std::numeric_limits<double>::infinity();
    expect_invalid([&] { Perception p(PerceptionConfig{}, cam, RobotConfig{}); }, "pitch_down_rad");
  }
  {
    RobotConfig robot;
    robot.height_m = 0.0;  // band top 0.1 m below the 0.19 m clearance
    expect_invalid([&] { Perception p(PerceptionConfig{}, CameraConfig{}, robot); }, "height_m");
  }
  {
    RobotConfig robot;
    robot.width_m = -1.0;
    expect_invalid([&] { Perception p(PerceptionConfig{}, CameraConfig{}, robot); }, "width_m");
  }
}

TEST(PerceptionConfig, BinsCoverTheFieldOfView) {
  Perception p(PerceptionConfig{}, CameraConfig{}, RobotConfig{});
  const FreeSpaceProfile& fs = p.scan().free_space;
  ASSERT_EQ(fs.size(), p.bin_count());
  // 87 deg horizontal FOV, pitched down: the ground projection spans a bit more (the lower
  // image corners reach about +-48 deg), and is centred on the camera heading (yaw 0).
  const double span = static_cast<double>(fs.size()) * fs.bearing_step_rad;
  EXPECT_GT(span, deg_to_rad(87.0));
  EXPECT_LT(span, deg_to_rad(100.0));
  EXPECT_NEAR(fs.bearing_min_rad + 0.5 * span, 0.0, 1e-9);
  EXPECT_NEAR(p.scan().fov_right_base.y(), -p.scan().fov_left_base.y(), 1e-9);
  EXPECT_LT(p.scan().fov_right_base.y(), 0.0);
}

}  // namespace
}  // namespace rb5
