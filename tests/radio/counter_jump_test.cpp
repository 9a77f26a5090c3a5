// Fault injection (issue 9): counter jumps and wrap points. One authentic frame far ahead must
// not lock out later e-stops; counters past 65535 keep working; resynchronisation is explicit
// (a new session).
#include <gtest/gtest.h>

#include "radio/base_link.hpp"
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
const Message kEstop = ModeCommand{TeleopMode::emergency_stop};

TEST(CounterJump, FarAheadFrameIsRefusedAndLaterEstopsStillWork) {
  BaseLink base(test_key(), BaseLinkConfig{}, counting_nonces(kBaseNonce));
  RobotLink robot(test_key(), RobotLinkConfig{}, nullptr, counting_nonces(kRobotNonce));
  double t_s = 0.0;
  ASSERT_TRUE(testing::join_in_process(robot, base, t_s));
  // An authentic frame 32 000 counters ahead (a second base station with the same key, a tool):
  const auto far = seal_frame(session_key(kRobot), kRobot, Direction::uplink, 32000,
                              ModeCommand{TeleopMode::manual}, robot.mic_bytes());
  const auto in = robot.on_frame(far, t_s);
  EXPECT_FALSE(in.result.frame);
  EXPECT_EQ(in.result.reason, RejectReason::counter_jump);
  EXPECT_NE(in.result.error.find("32000"), std::string::npos) << in.result.error;
  ASSERT_TRUE(base.has_session());
  EXPECT_TRUE(robot.joining());  // resynchronisation: a new session is on its way
  // The base station's next e-stop (counter 0 of its sealer) is accepted.
  base.send_command(kEstop);
  for (const double end_s = t_s + 2.0; t_s < end_s && !robot.output().estop_latched; t_s += 0.01)
    if (auto down = base.next_frame(t_s)) robot.on_frame(*down, t_s);
  EXPECT_TRUE(robot.output().estop_latched);
  // The rejoin completes and the link works in the new session.
  const int sessions = robot.stats().sessions;
  for (const double end_s = t_s + 3.0; t_s < end_s && robot.stats().sessions == sessions;
       t_s += 0.01)
    if (auto up = robot.next_frame(t_s, Telemetry{})) {
      auto reply = base.on_frame(*up, t_s);
      if (reply.reply) robot.on_frame(*reply.reply, t_s);
    }
  EXPECT_EQ(robot.stats().sessions, sessions + 1);
}

TEST(CounterJump, GapUpToTheLimitIsAcceptedOneMoreIsNot) {
  const Key128 key = session_key(kRobot);
  FrameOpener opener(key, kRobot, Direction::uplink, 4, 16384);
  EXPECT_TRUE(opener.open(seal_frame(key, kRobot, Direction::uplink, 0, kEstop)).frame);
  EXPECT_TRUE(opener.open(seal_frame(key, kRobot, Direction::uplink, 16384, kEstop)).frame);
  EXPECT_EQ(opener.open(seal_frame(key, kRobot, Direction::uplink, 32769, kEstop)).reason,
            RejectReason::counter_jump);
  // A fresh session window: the first counter must be within the gap of 0.
  FrameOpener fresh(key, kRobot, Direction::uplink, 4, 16384);
  EXPECT_EQ(fresh.open(seal_frame(key, kRobot, Direction::uplink, 16384, kEstop)).reason,
            RejectReason::counter_jump);
  EXPECT_TRUE(fresh.open(seal_frame(key, kRobot, Direction::uplink, 16383, kEstop)).frame);
}

TEST(CounterJump, EstopsWorkAcrossThe16BitWrap) {
  const Key128 key = session_key(kRobot);
  for (const std::uint32_t start : {65534u, 65535u, 131070u}) {
    FrameOpener robot(key, kRobot, Direction::uplink);
    ReplayWindow window;
    window.any_accepted = true;
    window.highest = start - 1;  // the robot followed the session up to here
    window.seen_mask = 1;
    robot.restore_window(window);
    FrameSealer base(key, kRobot, Direction::uplink, start);
    for (int i = 0; i < 4; ++i) {
      std::uint32_t counter = 0;
      const auto frame = base.seal(kEstop, &counter);
      ASSERT_TRUE(frame);
      const OpenResult opened = robot.open(*frame);
      ASSERT_TRUE(opened.frame) << "counter " << counter << ": " << opened.error;
      EXPECT_EQ(opened.frame->counter, counter);
    }
  }
}

TEST(CounterJump, LostFramesAcrossTheWrapStillAuthenticate) {
  const Key128 key = session_key(kRobot);
  FrameOpener robot(key, kRobot, Direction::uplink);
  robot.restore_window(ReplayWindow{true, 65400, 1});  // the robot followed the session so far
  ASSERT_TRUE(robot.open(seal_frame(key, kRobot, Direction::uplink, 65500, kEstop)).frame);
  // 100 frames lost across 65535 -> 65536: the high bits are rebuilt from the window.
  const OpenResult opened = robot.open(seal_frame(key, kRobot, Direction::uplink, 65600, kEstop));
  ASSERT_TRUE(opened.frame) << opened.error;
  EXPECT_EQ(opened.frame->counter, 65600u);
  EXPECT_EQ(robot.lost_frames(), 99u + 99u);
}

TEST(CounterJump, CounterAbove65535AfterRestartIsAClearCounterJumpNotASilentLockout) {
  // Before sessions, a restarted robot rebuilt 70000 as 4464 and every frame failed (bad_mic).
  // A new session starts both counters at 0; a stray frame from the old numbering is refused
  // with its reason, and the session's own counters work.
  const Key128 key = session_key(kRobot);
  FrameOpener fresh(key, kRobot, Direction::uplink);
  const OpenResult stray = fresh.open(seal_frame(key, kRobot, Direction::uplink, 70000, kEstop));
  EXPECT_FALSE(stray.frame);
  FrameSealer base(key, kRobot, Direction::uplink);
  EXPECT_TRUE(fresh.open(*base.seal(kEstop)).frame);
}

TEST(CounterJump, ExhaustedSendCounterStartsANewSession) {
  FrameSealer sealer(session_key(kRobot), kRobot, Direction::uplink, 0xFFFFFFFFu);
  EXPECT_TRUE(sealer.seal(kEstop));
  EXPECT_FALSE(sealer.seal(kEstop));  // never wraps: the links rejoin (robot_link.cpp seal())
}

}  // namespace
}  // namespace rb5::radio
