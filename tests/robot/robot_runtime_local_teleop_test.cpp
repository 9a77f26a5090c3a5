// RobotRuntime with a local teleoperation source (RobotRuntime::set_local_teleop, as the ROS
// node's take-over services use it): a take-over puts the explorer into Manual and the person's
// joystick reaches the motors through the radio's rules (expiry, e-stop latch, quiet link);
// a hand-back resumes autonomy from the new pose. With the radio link too, the more cautious
// source decides.
#include <gtest/gtest.h>

#include "radio/teleop_state_machine.hpp"
#include "robot/robot_runtime.hpp"
#include "runtime_harness.hpp"

namespace rb5::robot {
namespace {

struct LocalLoop : test::ClosedLoop {
  radio::TeleopStateMachine teleop{radio::TeleopConfig{0.5, 3.0, world.config.robot}};

  /// Runs to `until_s`; `drive` (when set) is sent after every step, as a teleop topic would.
  void drive(RobotRuntime& runtime, double until_s,
             const std::optional<radio::DriveCommand>& command = std::nullopt) {
    run(runtime, until_s, [&] {
      if (command) teleop.on_message(*command, world.time_s);
    });
  }
  void send(const radio::Message& m) { teleop.on_message(m, world.time_s); }
};

TEST(RuntimeLocalTeleop, TakeOverPutsTheExplorerIntoManualAndHandBackResumesAutonomy) {
  LocalLoop loop;
  loop.world.config.explorer.blind_frames_to_stuck = 3;
  loop.world.camera_blind = true;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  runtime.set_local_teleop(&loop.teleop);
  EXPECT_EQ(runtime.driver(), Driver::kHold) << "the state machine boots holding";
  loop.send(radio::ModeCommand{radio::TeleopMode::autonomous});
  loop.drive(runtime, 4.0);
  ASSERT_EQ(runtime.explorer().state(), ExplorerState::kStuck);
  ASSERT_EQ(runtime.counters().help_requests, 1u);

  // The person takes over and drives forward at 40 %: the explorer is Manual, the joystick
  // (the radio's mapping) reaches the motors.
  loop.send(radio::ModeCommand{radio::TeleopMode::manual});
  loop.world.camera_blind = false;
  const double x0 = loop.world.pose.x_m;
  loop.drive(runtime, 6.0, radio::DriveCommand{0, 40});
  EXPECT_EQ(runtime.driver(), Driver::kManual);
  EXPECT_EQ(runtime.explorer().state(), ExplorerState::kManual);
  EXPECT_DOUBLE_EQ(loop.motors.current.linear_mps, 0.4 * loop.world.config.robot.max_speed_mps);
  EXPECT_GT(loop.world.pose.x_m, x0 + 0.3);

  // The joystick goes quiet: zero after the drive timeout (0.5 s), still manual.
  loop.drive(runtime, 6.7);
  EXPECT_EQ(loop.motors.current, WheelCommand{});
  EXPECT_EQ(runtime.explorer().state(), ExplorerState::kManual);

  // Hand back: the explorer resumes from the new pose and drives on its own.
  loop.send(radio::HandBack{});
  const double x1 = loop.world.pose.x_m;
  loop.drive(runtime, 12.0);
  EXPECT_EQ(runtime.driver(), Driver::kAutonomy);
  EXPECT_NE(runtime.explorer().state(), ExplorerState::kManual);
  EXPECT_NE(runtime.explorer().state(), ExplorerState::kStuck);
  EXPECT_GT(loop.world.pose.x_m, x1 + 0.5) << "autonomy drives again after the hand-back";
  EXPECT_GE(loop.log.count("driver"), 3u);
}

TEST(RuntimeLocalTeleop, EstopLatchesAndAQuietManualSessionHolds) {
  LocalLoop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  runtime.set_local_teleop(&loop.teleop);
  loop.send(radio::ModeCommand{radio::TeleopMode::autonomous});
  loop.drive(runtime, 3.0);
  ASSERT_GT(loop.motors.current.linear_mps, 0.0);

  loop.send(radio::ModeCommand{radio::TeleopMode::emergency_stop});
  loop.drive(runtime, 3.5);
  const int stops = loop.motors.stops;
  EXPECT_EQ(loop.teleop.on_message(radio::HandBack{}, loop.world.time_s),
            radio::AckStatus::refused_estop_latched);
  loop.drive(runtime, 4.5, radio::DriveCommand{0, 100});
  EXPECT_EQ(runtime.driver(), Driver::kEstop);
  EXPECT_EQ(runtime.explorer().state(), ExplorerState::kManual);
  EXPECT_GE(loop.motors.stops - stops, 19) << "STOP at every control tick while latched";
  EXPECT_EQ(loop.motors.current, WheelCommand{});

  // Released: hold (never straight back to motion); manual, then nothing more is heard for
  // longer than the link timeout (3 s): hold.
  loop.send(radio::EstopRelease{});
  loop.drive(runtime, 5.0);
  EXPECT_EQ(runtime.driver(), Driver::kHold);
  loop.send(radio::ModeCommand{radio::TeleopMode::manual});
  loop.drive(runtime, 5.5, radio::DriveCommand{20, 0});
  EXPECT_EQ(runtime.driver(), Driver::kManual);
  EXPECT_LT(loop.motors.current.angular_radps, 0.0) << "turn > 0 is to the right";
  loop.drive(runtime, 9.0);
  EXPECT_EQ(runtime.driver(), Driver::kHold);
  EXPECT_EQ(loop.motors.current, WheelCommand{});
}

// With the radio too: the radio boots holding, so a local "autonomous" does not move the robot;
// a local take-over does (a person drives), and a local e-stop overrides the radio.
TEST(RuntimeLocalTeleop, WithTheRadioTheMoreCautiousSourceDecides) {
  LocalLoop loop;
  test::MemoryRadioPair radios;
  radio::RobotLinkConfig rc;
  rc.robot_id = 5;
  const radio::Key128 key{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  radio::RobotLink link(key, rc);
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log, {},
                       TeleopPorts{link, radios.robot});
  runtime.set_local_teleop(&loop.teleop);
  loop.send(radio::ModeCommand{radio::TeleopMode::autonomous});
  loop.drive(runtime, 2.0);
  EXPECT_EQ(runtime.driver(), Driver::kHold) << "the radio (no base station yet) holds";
  EXPECT_LT(std::abs(loop.world.pose.x_m), 1e-9);
  loop.send(radio::ModeCommand{radio::TeleopMode::manual});
  loop.drive(runtime, 3.0, radio::DriveCommand{0, 40});
  EXPECT_EQ(runtime.driver(), Driver::kManual);
  EXPECT_DOUBLE_EQ(loop.motors.current.linear_mps, 0.4 * loop.world.config.robot.max_speed_mps);
  loop.send(radio::ModeCommand{radio::TeleopMode::emergency_stop});
  loop.drive(runtime, 3.5);
  EXPECT_EQ(runtime.driver(), Driver::kEstop);
  EXPECT_EQ(loop.motors.current, WheelCommand{});
}

}  // namespace
}  // namespace rb5::robot
