// The ROS-side teleop as the base station's messages (src/ros/ros_teleop.hpp): each service is
// the LoRa message it stands for, and a teleop Twist is the joystick command that gives it.
#include "ros/ros_teleop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rb5::ros1 {
namespace {

TEST(RosTeleop, EachRequestIsTheBaseStationsMessage) {
  EXPECT_EQ(teleop_message(TeleopRequest::kTakeOver),
            radio::Message(radio::ModeCommand{radio::TeleopMode::manual}));
  EXPECT_EQ(teleop_message(TeleopRequest::kHandBack), radio::Message(radio::HandBack{}));
  EXPECT_EQ(teleop_message(TeleopRequest::kHold),
            radio::Message(radio::ModeCommand{radio::TeleopMode::hold}));
  EXPECT_EQ(teleop_message(TeleopRequest::kEstop),
            radio::Message(radio::ModeCommand{radio::TeleopMode::emergency_stop}));
  EXPECT_EQ(teleop_message(TeleopRequest::kReleaseEstop), radio::Message(radio::EstopRelease{}));
  EXPECT_STREQ(to_string(TeleopRequest::kTakeOver), "take_over");
  EXPECT_STREQ(to_string(TeleopRequest::kReleaseEstop), "release_estop");
}

// rb5/teleop/request carries the names: each reads back as its request, nothing else does.
TEST(RosTeleop, RequestNamesReadBack) {
  for (auto r : {TeleopRequest::kTakeOver, TeleopRequest::kHandBack, TeleopRequest::kHold,
                 TeleopRequest::kEstop, TeleopRequest::kReleaseEstop}) {
    EXPECT_EQ(teleop_request_from(to_string(r)), r) << to_string(r);
  }
  EXPECT_FALSE(teleop_request_from("take over"));
  EXPECT_FALSE(teleop_request_from("TAKE_OVER"));
  EXPECT_FALSE(teleop_request_from(""));
  EXPECT_FALSE(teleop_request_from("take_over "));
}

TEST(RosTeleop, TwistBecomesTheJoystickCommandThatGivesIt) {
  const RobotConfig robot;  // 0.5 m/s, 0.8 rad/s
  const auto d = drive_from_twist(0.2, -0.16, robot);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->forward, 40);
  EXPECT_EQ(d->turn, 20) << "clockwise (negative angular.z) is a turn to the right";
  const WheelCommand w = radio::to_wheel_command(*d, robot);
  EXPECT_NEAR(w.linear_mps, 0.2, 1e-12);
  EXPECT_NEAR(w.angular_radps, -0.16, 1e-12);
  // Beyond the robot's limits: clamped, as a joystick at its stop.
  const auto fast = drive_from_twist(3.0, 5.0, robot);
  ASSERT_TRUE(fast);
  EXPECT_EQ(fast->forward, 100);
  EXPECT_EQ(fast->turn, -100);
  EXPECT_FALSE(drive_from_twist(std::numeric_limits<double>::quiet_NaN(), 0.0, robot));
  EXPECT_FALSE(drive_from_twist(0.0, std::numeric_limits<double>::infinity(), robot));
}

// The services drive the radio's state machine: the same latch, expiry and quiet-link rules.
TEST(RosTeleop, TheServicesFollowTheLoraRules) {
  radio::TeleopStateMachine teleop(ros_teleop_config(0.5, 3.0, RobotConfig{}));
  teleop.on_message(radio::ModeCommand{radio::TeleopMode::autonomous}, 0.0);
  EXPECT_EQ(teleop.on_message(teleop_message(TeleopRequest::kTakeOver), 1.0),
            radio::AckStatus::accepted);
  teleop.on_message(*drive_from_twist(0.25, 0.0, RobotConfig{}), 1.0);
  EXPECT_NEAR(teleop.update(1.2).command.linear_mps, 0.25, 1e-12);
  EXPECT_EQ(teleop.update(1.6).command, WheelCommand{}) << "expired after 0.5 s";
  EXPECT_EQ(teleop.update(4.1).mode, radio::TeleopMode::hold) << "quiet for 3 s: hold";
  teleop.on_message(teleop_message(TeleopRequest::kEstop), 5.0);
  EXPECT_EQ(teleop.on_message(teleop_message(TeleopRequest::kHandBack), 5.1),
            radio::AckStatus::refused_estop_latched);
  teleop.on_message(teleop_message(TeleopRequest::kReleaseEstop), 5.2);
  EXPECT_EQ(teleop.update(5.3).mode, radio::TeleopMode::hold) << "released: hold, not motion";
  teleop.on_message(teleop_message(TeleopRequest::kHandBack), 5.4);
  EXPECT_EQ(teleop.update(5.5).mode, radio::TeleopMode::autonomous);
}

}  // namespace
}  // namespace rb5::ros1
