// Fault injection (issue 9): forged frames. MIC length per transport, bad-MIC frames
// rate-limited, and an alarm the base station sees in telemetry.
#include <gtest/gtest.h>

#include "radio/base_link.hpp"
#include "radio/forgery_guard.hpp"
#include "radio/robot_link.hpp"
#include "session_support.hpp"

namespace rb5::radio {
namespace {

using testing::counting_nonces;
using testing::kBaseNonce;
using testing::kRobotNonce;
using testing::session_key;
using testing::test_key;

constexpr std::uint8_t kRobot = 1;

/// A forged e-stop: right session frame layout, random MIC.
std::vector<std::uint8_t> forged(std::size_t mic_bytes, std::uint32_t counter) {
  auto frame = seal_frame(session_key(kRobot), kRobot, Direction::uplink, counter,
                          ModeCommand{TeleopMode::manual}, mic_bytes);
  frame.back() ^= 0x5A;
  return frame;
}

TEST(Forgery, UdpFramesCarryAnEightByteMicLoraFour) {
  RobotLinkConfig udp;
  EXPECT_EQ(RobotLink(test_key(), udp).mic_bytes(), 8u);
  EXPECT_EQ(frame_size(MessageType::drive, 8), 14u);
  RobotLinkConfig lora;
  lora.lora = LoraAirtime{};
  EXPECT_EQ(RobotLink(test_key(), lora).mic_bytes(), 4u);
  EXPECT_EQ(frame_size(MessageType::drive, 4), 10u);
  RobotLinkConfig bad;
  bad.security.mic_bytes = 2;
  EXPECT_THROW(RobotLink(test_key(), bad), std::invalid_argument);
  // A 4-byte-MIC frame offered to an 8-byte receiver is malformed, never half-checked.
  FrameOpener opener(session_key(kRobot), kRobot, Direction::uplink, 8);
  EXPECT_EQ(opener
                .open(seal_frame(session_key(kRobot), kRobot, Direction::uplink, 0,
                                 ModeCommand{TeleopMode::manual}, 4))
                .reason,
            RejectReason::malformed);
}

TEST(Forgery, BadMicFramesAreRateLimited) {
  ForgeryGuardConfig config;  // burst 16, 4 per second
  ForgeryGuard guard(config);
  int verified = 0;
  // A forger sends 1000 frames a second for 10 s.
  for (int i = 0; i < 10000; ++i) {
    const double t_s = i * 0.001;
    if (guard.admit(t_s)) {
      ++verified;
      guard.bad_mic(t_s);
    }
  }
  EXPECT_LE(verified, 16 + 4 * 10 + 1);  // burst + rate x time
  EXPECT_GE(verified, 16 + 4 * 10 - 1);
  EXPECT_EQ(guard.dropped_count(), 10000u - static_cast<std::uint64_t>(verified));
  EXPECT_TRUE(guard.alarm(10.0));
  EXPECT_TRUE(guard.alarm(19.5));
  EXPECT_FALSE(guard.alarm(20.01));  // 10 s after the last bad MIC (at most 10 s)
  // A clock stepping back earns no tokens.
  ForgeryGuard stepped(config);
  for (int i = 0; i < 16; ++i) stepped.bad_mic(100.0);
  EXPECT_FALSE(stepped.admit(100.0));
  EXPECT_FALSE(stepped.admit(50.0));
  EXPECT_FALSE(stepped.admit(100.1));
  EXPECT_THROW(ForgeryGuard(ForgeryGuardConfig{0.0, 4.0, 10.0}), std::invalid_argument);
}

TEST(Forgery, RobotRaisesTheAlarmAndTheBaseStationSeesIt) {
  BaseLink base(test_key(), BaseLinkConfig{}, counting_nonces(kBaseNonce));
  RobotLinkConfig config;
  config.telemetry_interval_s = 0.5;
  RobotLink robot(test_key(), config, nullptr, counting_nonces(kRobotNonce));
  double t_s = 0.0;
  ASSERT_TRUE(testing::join_in_process(robot, base, t_s));
  EXPECT_FALSE(robot.forgery_alarm(t_s));
  // 200 forged frames at once: 16 verified and refused, the rest dropped unverified.
  for (int i = 0; i < 200; ++i) robot.on_frame(forged(robot.mic_bytes(), 1 + i), t_s);
  EXPECT_EQ(robot.stats().rejected_bad_mic, 16);
  EXPECT_EQ(robot.stats().rejected_rate_limited, 184);
  EXPECT_EQ(robot.output().mode, TeleopMode::hold);  // no forged "manual" acted
  EXPECT_TRUE(robot.forgery_alarm(t_s));
  // The next telemetry carries the alarm and the count to the base station.
  bool seen = false;
  for (const double end_s = t_s + 2.0; t_s < end_s && !seen; t_s += 0.01)
    if (auto up = robot.next_frame(t_s, Telemetry{})) {
      base.on_frame(*up, t_s);
      seen = base.telemetry() && base.telemetry()->forgery_alarm;
    }
  ASSERT_TRUE(seen);
  EXPECT_EQ(base.telemetry()->uplink_bad_mic, 16);
  // Once the bucket refills, genuine frames get through again.
  t_s += 1.0;
  base.send_command(ModeCommand{TeleopMode::emergency_stop});
  for (const double end_s = t_s + 2.0; t_s < end_s && !robot.output().estop_latched; t_s += 0.01)
    if (auto down = base.next_frame(t_s)) robot.on_frame(*down, t_s);
  EXPECT_TRUE(robot.output().estop_latched);
}

TEST(Forgery, BaseStationCountsForgedDownlinkFrames) {
  BaseLink base(test_key(), BaseLinkConfig{}, counting_nonces(kBaseNonce));
  RobotLink robot(test_key(), RobotLinkConfig{}, nullptr, counting_nonces(kRobotNonce));
  double t_s = 0.0;
  ASSERT_TRUE(testing::join_in_process(robot, base, t_s));
  auto fake = seal_frame(session_key(kRobot), kRobot, Direction::downlink, 100, Telemetry{}, 8);
  fake[5] ^= 1;
  EXPECT_EQ(base.on_frame(fake, t_s).result.reason, RejectReason::bad_mic);
  EXPECT_EQ(base.stats().rejected_bad_mic, 1);
  EXPECT_TRUE(base.forgery_alarm(t_s));
}

}  // namespace
}  // namespace rb5::radio
