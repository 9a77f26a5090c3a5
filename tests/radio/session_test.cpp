// Fault injection (issue 9): restarts must not open the link. Every frame recorded before a
// restart (or a crash: nothing is saved at all) is refused afterwards, because each boot joins a
// new session with a fresh nonce and every frame's MIC is keyed by the session.
#include <gtest/gtest.h>

#include "radio/base_link.hpp"
#include "radio/robot_link.hpp"
#include "session_support.hpp"

namespace rb5::radio {
namespace {

using testing::counting_nonces;
using testing::join_in_process;
using testing::kBaseNonce;
using testing::kRobotNonce;
using testing::test_key;

/// Drives the robot for a while from the base station and records every uplink frame.
std::vector<std::vector<std::uint8_t>> drive_and_record(RobotLink& robot, BaseLink& base,
                                                        double& t_s) {
  std::vector<std::vector<std::uint8_t>> recorded;
  base.send_command(ModeCommand{TeleopMode::manual});
  base.set_joystick(DriveCommand{0, 100});
  for (const double end_s = t_s + 10.0; t_s < end_s; t_s += 0.01) {
    if (auto down = base.next_frame(t_s)) {
      recorded.push_back(*down);
      auto in = robot.on_frame(*down, t_s);
      if (in.reply) base.on_frame(*in.reply, t_s);
    }
    robot.update(t_s);
  }
  return recorded;
}

TEST(SessionRestart, RecordRestartReplayAcceptsNothing) {
  BaseLinkConfig base_config;
  base_config.timing = {0.2, 0.1};
  BaseLink base(test_key(), base_config, counting_nonces(kBaseNonce));
  RobotLinkConfig robot_config;
  double t_s = 0.0;
  std::vector<std::vector<std::uint8_t>> recorded;
  {
    RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce));
    ASSERT_TRUE(join_in_process(robot, base, t_s));
    recorded = drive_and_record(robot, base, t_s);
    ASSERT_GE(recorded.size(), 50u);
    EXPECT_DOUBLE_EQ(robot.output().command.linear_mps, 0.5);  // it did drive
  }
  // The robot restarts (power cut: nothing was saved) with a new random nonce.
  RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce + 1000));
  const int accepted_at_boot = robot.stats().accepted;
  // Replayed before it has joined: nothing counts.
  for (const auto& frame : recorded) robot.on_frame(frame, t_s);
  EXPECT_EQ(robot.stats().accepted, accepted_at_boot);
  // It joins the base station again; the attacker replays every recorded frame.
  base.set_joystick(std::nullopt);
  ASSERT_TRUE(join_in_process(robot, base, t_s));
  const int accepted_after_join = robot.stats().accepted;
  int bad_mic_before = robot.stats().rejected_bad_mic;
  for (const auto& frame : recorded) {
    const auto in = robot.on_frame(frame, t_s);
    EXPECT_FALSE(in.result.frame);
    EXPECT_FALSE(in.reply);
    t_s += 0.3;  // slowly: below the bad-MIC rate limit, each is verified and refused
    robot.update(t_s);
  }
  EXPECT_EQ(robot.stats().accepted, accepted_after_join) << "recorded frames were accepted";
  EXPECT_EQ(robot.stats().rejected_bad_mic - bad_mic_before, static_cast<int>(recorded.size()));
  EXPECT_EQ(robot.output().mode, TeleopMode::hold);
  EXPECT_EQ(robot.output().command, WheelCommand{});
  // The new session works: an e-stop from the base station gets through.
  base.send_command(ModeCommand{TeleopMode::emergency_stop});
  for (const double end_s = t_s + 2.0; t_s < end_s && !robot.output().estop_latched; t_s += 0.01)
    if (auto down = base.next_frame(t_s)) robot.on_frame(*down, t_s);
  EXPECT_TRUE(robot.output().estop_latched);
  (void)bad_mic_before;
}

TEST(SessionRestart, OldJoinAcceptOpensNoSession) {
  BaseLinkConfig base_config;
  BaseLink base(test_key(), base_config, counting_nonces(kBaseNonce));
  RobotLinkConfig robot_config;
  double t_s = 0.0;
  std::vector<std::uint8_t> old_accept;
  {
    RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce));
    const auto request = robot.next_frame(t_s, Telemetry{});
    ASSERT_TRUE(request);
    const auto in = base.on_frame(*request, t_s);
    ASSERT_TRUE(in.reply);
    old_accept = *in.reply;
    ASSERT_TRUE(robot.on_frame(old_accept, t_s).result.frame);
    EXPECT_TRUE(robot.has_session());
  }
  RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce + 7));
  const auto in = robot.on_frame(old_accept, t_s);
  EXPECT_FALSE(in.result.frame);
  EXPECT_EQ(in.result.reason, RejectReason::bad_mic);  // bound to the old robot nonce
  EXPECT_FALSE(robot.has_session());
}

TEST(SessionRestart, ReplayedJoinRequestDoesNotCutTheWorkingSession) {
  BaseLinkConfig base_config;
  base_config.timing = {0.2, 0.1};
  BaseLink base(test_key(), base_config, counting_nonces(kBaseNonce));
  RobotLinkConfig robot_config;
  double t_s = 0.0;
  // A first boot whose join request the attacker recorded.
  RobotLink first(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce));
  const auto old_request = first.next_frame(t_s, Telemetry{});
  ASSERT_TRUE(old_request);
  RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce + 50));
  ASSERT_TRUE(join_in_process(robot, base, t_s));
  // The replay makes the base station answer a join nobody will complete ...
  EXPECT_TRUE(base.on_frame(*old_request, t_s).result.frame);
  // ... while it keeps the robot's session: commands still arrive.
  base.send_command(ModeCommand{TeleopMode::emergency_stop});
  for (const double end_s = t_s + 2.0; t_s < end_s && !robot.output().estop_latched; t_s += 0.01)
    if (auto down = base.next_frame(t_s)) robot.on_frame(*down, t_s);
  EXPECT_TRUE(robot.output().estop_latched);
  EXPECT_TRUE(base.has_session());
}

TEST(SessionRestart, BaseStationRestartRejoinsAndOldCommandsStayDead) {
  RobotLinkConfig robot_config;
  robot_config.security.mic_bytes = 8;
  BaseLinkConfig base_config;
  base_config.security.mic_bytes = 8;
  base_config.timing = {0.2, 0.1};
  RobotLink robot(test_key(), robot_config, nullptr, counting_nonces(kRobotNonce));
  double t_s = 0.0;
  std::vector<std::vector<std::uint8_t>> recorded;
  {
    BaseLink base(test_key(), base_config, counting_nonces(kBaseNonce));
    ASSERT_TRUE(join_in_process(robot, base, t_s));
    recorded = drive_and_record(robot, base, t_s);
  }
  // The new base station has no session: it asks the robot to join again (rejoin request).
  BaseLink base(test_key(), base_config, counting_nonces(kBaseNonce + 1));
  const int sessions = robot.stats().sessions;
  for (const double end_s = t_s + 5.0; t_s < end_s && !base.has_session(); t_s += 0.01) {
    if (auto down = base.next_frame(t_s)) robot.on_frame(*down, t_s);
    if (auto up = robot.next_frame(t_s, Telemetry{})) {
      auto in = base.on_frame(*up, t_s);
      if (in.reply) robot.on_frame(*in.reply, t_s);
    }
  }
  ASSERT_TRUE(base.has_session());
  EXPECT_EQ(robot.stats().sessions, sessions + 1);
  const int accepted = robot.stats().accepted;
  for (const auto& frame : recorded) {
    robot.on_frame(frame, t_s);
    t_s += 0.3;
  }
  EXPECT_EQ(robot.stats().accepted, accepted);
}

}  // namespace
}  // namespace rb5::radio
