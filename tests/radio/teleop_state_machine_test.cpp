#include "radio/teleop_state_machine.hpp"

#include <gtest/gtest.h>

namespace rb5::radio {
namespace {

TEST(Teleop, JoystickMappingUsesRobotLimits) {
  RobotConfig robot;  // 0.5 m/s, 0.8 rad/s
  const WheelCommand c = to_wheel_command(DriveCommand{50, 100}, robot);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.5);
  EXPECT_DOUBLE_EQ(c.angular_radps, -0.4);  // turn right = clockwise
  EXPECT_DOUBLE_EQ(to_wheel_command(DriveCommand{-100, -20}, robot).angular_radps, 0.8);
  EXPECT_DOUBLE_EQ(to_wheel_command(DriveCommand{-100, -20}, robot).linear_mps, -0.1);
}

TEST(Teleop, DriveCommandsExpireAfterOneSecond) {
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  sm.on_message(DriveCommand{0, 100}, 0.1);
  EXPECT_DOUBLE_EQ(sm.update(0.5).command.linear_mps, 0.5);
  EXPECT_DOUBLE_EQ(sm.update(1.1).command.linear_mps, 0.5);
  const TeleopOutput& out = sm.update(1.11);
  EXPECT_EQ(out.command, WheelCommand{});
  EXPECT_TRUE(out.drive_expired);
  EXPECT_EQ(out.mode, TeleopMode::manual);
}

TEST(Teleop, DriveIgnoredOutsideManual) {
  TeleopStateMachine sm;
  sm.on_message(HandBack{}, 0.0);
  sm.on_message(DriveCommand{0, 100}, 0.0);
  EXPECT_EQ(sm.update(0.1).command, WheelCommand{});
  EXPECT_TRUE(sm.output().autonomy_drives);
}

TEST(Teleop, EmergencyStopLatchesUntilReleased) {
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  sm.on_message(DriveCommand{0, 100}, 0.0);
  EXPECT_EQ(sm.on_message(ModeCommand{TeleopMode::emergency_stop}, 0.1), AckStatus::accepted);
  EXPECT_EQ(sm.update(0.1).command, WheelCommand{});
  EXPECT_EQ(sm.on_message(ModeCommand{TeleopMode::manual}, 0.2), AckStatus::refused_estop_latched);
  EXPECT_EQ(sm.on_message(HandBack{}, 0.3), AckStatus::refused_estop_latched);
  EXPECT_EQ(sm.on_message(PositionCommand{1, 2}, 0.3), AckStatus::refused_estop_latched);
  sm.on_message(DriveCommand{0, 100}, 0.4);
  EXPECT_EQ(sm.update(0.4).mode, TeleopMode::emergency_stop);
  EXPECT_EQ(sm.output().command, WheelCommand{});
  EXPECT_FALSE(sm.output().autonomy_drives);
  // Still latched long after (no timeout releases it).
  EXPECT_TRUE(sm.update(100.0).estop_latched);
  EXPECT_EQ(sm.on_message(EstopRelease{}, 100.0), AckStatus::accepted);
  EXPECT_EQ(sm.update(100.0).mode, TeleopMode::hold);  // not back to motion by itself
  EXPECT_FALSE(sm.output().estop_latched);
}

TEST(Teleop, AutonomyResumesOnlyOnHandBack) {
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  EXPECT_FALSE(sm.update(0.0).autonomy_drives);
  sm.on_message(ModeCommand{TeleopMode::hold}, 1.0);
  EXPECT_EQ(sm.update(50.0).mode, TeleopMode::hold);  // hold stays hold, quiet link or not
  EXPECT_FALSE(sm.output().autonomy_drives);
  sm.on_message(HandBack{}, 51.0);
  EXPECT_EQ(sm.update(51.0).mode, TeleopMode::autonomous);
  EXPECT_TRUE(sm.output().autonomy_drives);
}

TEST(Teleop, QuietLinkInManualMeansHold) {
  TeleopConfig config;
  config.link_timeout_s = 3.0;
  TeleopStateMachine sm(config);
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  sm.on_message(DriveCommand{0, 50}, 2.0);
  EXPECT_EQ(sm.update(4.9).mode, TeleopMode::manual);
  EXPECT_EQ(sm.update(5.01).mode, TeleopMode::hold);
  EXPECT_EQ(sm.output().command, WheelCommand{});
  // A late drive command does not restart motion in hold.
  sm.on_message(DriveCommand{0, 50}, 5.1);
  EXPECT_EQ(sm.update(5.1).command, WheelCommand{});
}

TEST(Teleop, QuietLinkInAutonomousKeepsExploring) {
  TeleopStateMachine sm;
  sm.on_message(HandBack{}, 0.0);
  EXPECT_EQ(sm.update(1000.0).mode, TeleopMode::autonomous);
}

TEST(Teleop, PositionCommandSetsAGoalForTheExplorer) {
  TeleopStateMachine sm;
  sm.on_message(PositionCommand{3.0, -1.5}, 0.0);
  const TeleopOutput& out = sm.update(0.5);
  ASSERT_TRUE(out.goal);
  EXPECT_DOUBLE_EQ(out.goal->x_m, 3.0);
  EXPECT_TRUE(out.autonomy_drives);
  EXPECT_FALSE(out.drive_expired);
  sm.on_message(DriveCommand{0, 10}, 1.0);  // joystick takes over from the goal
  EXPECT_FALSE(sm.update(1.0).goal);
  EXPECT_FALSE(sm.output().autonomy_drives);
}

}  // namespace
}  // namespace rb5::radio
