// The simulated body: limits, slip, collisions against tall cells, driving over low ones.
#include "sim/skid_steer_robot.hpp"

#include <gtest/gtest.h>

#include "sim_scenes.hpp"

namespace rb5::sim {
namespace {

using testing::add_box;
using testing::empty_grid;

TEST(SkidSteerRobot, DrivingIntoAWallIsCountedAndStops) {
  HeightGrid g = empty_grid(-2.0, -3.0, 8.0, 3.0);
  add_box(g, 4.0, -3.0, 4.2, 3.0, 2.5);  // wall face at x = 4.0
  const RobotConfig robot;
  const CollisionMap c(g, robot);
  SkidSteerRobot body(c, robot, SlipConfig{}, Pose2{0.0, 0.0, 0.0}, 7);
  double max_x = 0.0;
  for (int k = 0; k < 3000; ++k) {  // 30 s full speed ahead
    body.step({0.5, 0.0}, 0.01);
    max_x = std::max(max_x, body.pose_map().x_m);
    ASSERT_FALSE(c.collides(body.pose_map()));
  }
  EXPECT_EQ(body.collisions(), 1);  // one contact, held
  EXPECT_TRUE(body.in_contact());
  // The front (x + 0.4955) stopped at the wall, not through it.
  EXPECT_LE(max_x + 0.5 * robot.length_m, 4.0 + 1e-9);
  EXPECT_GT(max_x + 0.5 * robot.length_m, 3.9);
  EXPECT_DOUBLE_EQ(body.linear_mps(), 0.0);
  // Backing off and driving in again is a second collision.
  for (int k = 0; k < 200; ++k) body.step({-0.3, 0.0}, 0.01);
  EXPECT_FALSE(body.in_contact());
  for (int k = 0; k < 1000; ++k) body.step({0.5, 0.0}, 0.01);
  EXPECT_EQ(body.collisions(), 2);
}

TEST(SkidSteerRobot, DrivesOverObstaclesLowerThanTheClearance) {
  HeightGrid g = empty_grid(-2.0, -3.0, 8.0, 3.0);
  add_box(g, 2.0, -3.0, 2.3, 3.0, 0.15);  // a 0.15 m cable protector across the way
  const RobotConfig robot;
  const CollisionMap c(g, robot);
  SkidSteerRobot body(c, robot, SlipConfig{}, Pose2{0.0, 0.0, 0.0}, 7);
  for (int k = 0; k < 1200; ++k) body.step({0.5, 0.0}, 0.01);
  EXPECT_EQ(body.collisions(), 0);
  EXPECT_GT(body.pose_map().x_m, 4.0);
}

TEST(SkidSteerRobot, LimitsAndSlip) {
  const HeightGrid g = empty_grid(-20.0, -20.0, 20.0, 20.0);
  RobotConfig robot;
  const CollisionMap c(g, robot);
  SlipConfig slip;
  slip.turn_slip_jitter = 0.0;
  slip.lateral_creep_m_per_rad = 0.0;
  SkidSteerRobot body(c, robot, slip, Pose2{}, 3);
  // Acceleration limit: after 0.4 s at most 0.2 m/s.
  for (int k = 0; k < 40; ++k) body.step({5.0, 0.0}, 0.01);
  EXPECT_NEAR(body.linear_mps(), robot.max_accel_mps2 * 0.4, 1e-9);
  // Speed limit.
  for (int k = 0; k < 300; ++k) body.step({5.0, 0.0}, 0.01);
  EXPECT_DOUBLE_EQ(body.linear_mps(), robot.max_speed_mps);
  // Turning in place: the achieved yaw over 2 s is (1 - slip) of the commanded rate.
  SkidSteerRobot turner(c, robot, slip, Pose2{}, 3);
  for (int k = 0; k < 100; ++k) turner.step({0.0, 0.4}, 0.01);  // spin up (0.25 s), then hold
  const double yaw0 = turner.pose_map().yaw_rad;
  for (int k = 0; k < 200; ++k) turner.step({0.0, 0.4}, 0.01);
  EXPECT_NEAR(wrap_angle(turner.pose_map().yaw_rad - yaw0), 0.4 * 2.0 * (1.0 - slip.turn_slip_mean),
              1e-6);
  EXPECT_NEAR(turner.pose_map().position().norm(), 0.0, 1e-9);
  // Non-finite commands are ignored (treated as stop).
  turner.step({std::nan(""), std::nan("")}, 0.01);
  EXPECT_TRUE(turner.pose_map().is_finite());
}

}  // namespace
}  // namespace rb5::sim
