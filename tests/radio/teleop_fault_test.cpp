// Fault injection (issue 9): the robot boots into hold, and a clock that steps back or gives NaN
// never keeps a drive command alive.
#include <gtest/gtest.h>

#include <limits>

#include "radio/teleop_state_machine.hpp"

namespace rb5::radio {
namespace {

TEST(TeleopFault, BootsIntoHoldUntilTheBaseStationSaysOtherwise) {
  TeleopStateMachine sm;
  const TeleopOutput& out = sm.update(0.0);
  EXPECT_EQ(out.mode, TeleopMode::hold);
  EXPECT_FALSE(out.autonomy_drives);
  EXPECT_EQ(out.command, WheelCommand{});
  EXPECT_EQ(sm.update(1000.0).mode, TeleopMode::hold);  // a quiet link releases nothing
  sm.on_message(HandBack{}, 1000.0);
  EXPECT_TRUE(sm.update(1000.0).autonomy_drives);
}

TEST(TeleopFault, BootsIntoTheEstopThatWasLatchedBeforeTheRestart) {
  TeleopStateMachine sm(TeleopConfig{}, TeleopBootState{true});
  EXPECT_EQ(sm.update(0.0).mode, TeleopMode::emergency_stop);
  EXPECT_TRUE(sm.output().estop_latched);
  EXPECT_EQ(sm.on_message(HandBack{}, 0.1), AckStatus::refused_estop_latched);
  EXPECT_EQ(sm.on_message(EstopRelease{}, 0.2), AckStatus::accepted);
  EXPECT_EQ(sm.update(0.2).mode, TeleopMode::hold);
}

TEST(TeleopFault, ClockStepBackwardsEndsTheDriveCommand) {
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 100.0);
  sm.on_message(DriveCommand{0, 100}, 100.0);
  EXPECT_DOUBLE_EQ(sm.update(100.5).command.linear_mps, 0.5);
  // The clock steps back 60 s: now - last_drive is negative and would never pass the timeout.
  const TeleopOutput& out = sm.update(40.5);
  EXPECT_EQ(out.command, WheelCommand{});
  EXPECT_EQ(out.mode, TeleopMode::hold);
  EXPECT_EQ(sm.update(41.0).command, WheelCommand{});
  // The new timeline works normally: manual and a drive command again, expiring after 1 s.
  sm.on_message(ModeCommand{TeleopMode::manual}, 41.0);
  sm.on_message(DriveCommand{0, 100}, 41.0);
  EXPECT_DOUBLE_EQ(sm.update(41.5).command.linear_mps, 0.5);
  EXPECT_EQ(sm.update(42.1).command, WheelCommand{});
}

TEST(TeleopFault, StepBackwardsBetweenMessageAndTickEndsTheDriveCommand) {
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  sm.on_message(DriveCommand{0, 100}, 50.0);  // stamped by a clock that then steps back
  EXPECT_EQ(sm.update(10.0).command, WheelCommand{});
}

TEST(TeleopFault, NanTimeEndsTheDriveCommandAndArmsNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TeleopStateMachine sm;
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.0);
  sm.on_message(DriveCommand{0, 100}, 0.1);
  EXPECT_DOUBLE_EQ(sm.update(0.2).command.linear_mps, 0.5);
  EXPECT_EQ(sm.update(nan).command, WheelCommand{});
  EXPECT_EQ(sm.output().mode, TeleopMode::hold);
  // A drive command stamped NaN never arms, and an e-stop stamped NaN still latches.
  sm.on_message(ModeCommand{TeleopMode::manual}, 0.3);
  sm.on_message(DriveCommand{0, 100}, nan);
  EXPECT_EQ(sm.update(0.4).command, WheelCommand{});
  sm.on_message(ModeCommand{TeleopMode::emergency_stop}, nan);
  EXPECT_TRUE(sm.update(0.5).estop_latched);
  EXPECT_EQ(sm.update(std::numeric_limits<double>::infinity()).command, WheelCommand{});
}

}  // namespace
}  // namespace rb5::radio
