// Fault injection (issue 9): over UDP, a stranger's datagram must not redirect acks and telemetry;
// replies go only to the sender of the last authentic frame.
#include <gtest/gtest.h>

#include "link_harness.hpp"
#include "radio/udp_transport.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

TEST(UdpPeer, RepliesGoOnlyToTheSenderOfTheLastAuthenticFrame) {
  UdpTransport robot_udp({"127.0.0.1", 0, "127.0.0.1", 0});
  UdpTransport stranger({"127.0.0.1", 0, "127.0.0.1", robot_udp.local_port()});
  UdpTransport base_udp({"127.0.0.1", 0, "127.0.0.1", robot_udp.local_port()});
  const auto epoch = std::chrono::steady_clock::now();
  RobotLinkConfig robot_config;
  robot_config.telemetry_interval_s = 0.05;
  testing::RobotSide robot(robot_udp, testing::test_key(), robot_config, epoch);
  robot.start();

  // The stranger speaks first, with a forged frame: no peer yet, nothing is sent to it.
  Key128 wrong = testing::test_key();
  wrong[0] ^= 0x80;
  ASSERT_TRUE(stranger.send(seal_frame(wrong, 1, Direction::uplink, 0, HandBack{})));
  ASSERT_TRUE(testing::wait_until([&] { return robot.snapshot().rejections.size() == 1; }, 1s));
  EXPECT_EQ(robot_udp.peer(), "");
  EXPECT_FALSE(stranger.receive(200ms)) << "the robot answered an unauthenticated sender";

  // The base station's authentic frame makes it the peer; telemetry then reaches it.
  BaseLinkConfig base_config;
  base_config.timing = {0.05, 0.1};
  BaseLink base(testing::test_key(), base_config);
  base.send_command(HandBack{});
  ASSERT_TRUE(testing::wait_until(
      [&] {
        testing::base_step(base_udp, base, epoch);
        return base.telemetry().has_value();
      },
      2s));
  EXPECT_EQ(robot_udp.peer(), "127.0.0.1:" + std::to_string(base_udp.local_port()));

  // Another forged datagram from the stranger changes nothing.
  ASSERT_TRUE(stranger.send(seal_frame(wrong, 1, Direction::uplink, 1, HandBack{})));
  ASSERT_TRUE(testing::wait_until([&] { return robot.snapshot().rejections.size() == 2; }, 1s));
  EXPECT_EQ(robot_udp.peer(), "127.0.0.1:" + std::to_string(base_udp.local_port()));
  EXPECT_FALSE(stranger.receive(200ms));
  robot.stop();
}

}  // namespace
}  // namespace rb5::radio
