// The same frames over UDP on loopback (the Wi-Fi path).
#include <gtest/gtest.h>

#include "link_harness.hpp"
#include "radio/udp_transport.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

TEST(UdpLink, CommandsArriveAndTamperedFramesAreRejected) {
  UdpTransport robot_udp({"127.0.0.1", 0, "127.0.0.1", 0});
  UdpTransport base_udp({"127.0.0.1", 0, "127.0.0.1", robot_udp.local_port()});
  const auto epoch = std::chrono::steady_clock::now();
  RobotLinkConfig robot_config;
  robot_config.robot_id = 9;
  testing::RobotSide robot(robot_udp, testing::test_key(), robot_config, epoch);
  robot.start();
  BaseLinkConfig base_config;
  base_config.robot_id = 9;
  base_config.timing = {0.05, 0.1};  // Wi-Fi: no airtime to respect
  BaseLink base(testing::test_key(), base_config);
  EXPECT_EQ(base.mic_bytes(), kUdpMicBytes);  // 8-byte MICs without LoRa
  const auto join_deadline = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < join_deadline && !base.has_session())
    testing::base_step(base_udp, base, epoch);
  ASSERT_TRUE(base.has_session());

  // A forged frame (the root key is not the session key): rejected, nothing acts.
  ASSERT_TRUE(base_udp.send(
      seal_frame(testing::test_key(), 9, Direction::uplink, 0, ModeCommand{}, kUdpMicBytes)));
  ASSERT_TRUE(testing::wait_until([&] { return robot.snapshot().rejections.size() == 1; }, 1s));
  EXPECT_EQ(robot.snapshot().rejections[0], RejectReason::bad_mic);

  base.send_command(ModeCommand{TeleopMode::manual});
  base.set_joystick(DriveCommand{0, 40});
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < deadline &&
         robot.snapshot().output.command.linear_mps == 0.0)
    testing::base_step(base_udp, base, epoch);
  EXPECT_DOUBLE_EQ(robot.snapshot().output.command.linear_mps, 0.2);
  bool delivered = false;
  for (int i = 0; i < 100 && !delivered; ++i) {
    testing::base_step(base_udp, base, epoch);
    for (const auto& r : base.take_reports()) delivered = r.delivered;
  }
  EXPECT_TRUE(delivered);
  robot.stop();
}

}  // namespace
}  // namespace rb5::radio
