// The links under LoRa rules, in simulated time: dwell limit and duty cycle.
#include <gtest/gtest.h>

#include "radio/base_link.hpp"
#include "radio/robot_link.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

LoraAirtime lora(int sf, double duty) {
  LoraAirtime a;
  a.params.spreading_factor = sf;
  a.policy.duty_cycle = duty;
  return a;
}

TEST(LinkDutyCycle, BaseStationDriveRateFollowsAirtimeAndDutyCycle) {
  BaseLinkConfig config;
  config.lora = lora(7, 0.01);
  config.timing = lora_link_timing(config.lora->params, config.lora->policy);
  BaseLink base(testing::test_key(), config);
  RobotLinkConfig robot_config;
  robot_config.lora = config.lora;
  RobotLink robot(testing::test_key(), robot_config);
  double t_s = 0.0;
  ASSERT_TRUE(testing::join_in_process(robot, base, t_s, 60.0));
  const int t0_ms = static_cast<int>(t_s * 1000.0) + 10000;  // the join's airtime paid back
  base.set_joystick(DriveCommand{0, 50});
  std::vector<double> sent_at_s;
  for (int ms = t0_ms; ms <= t0_ms + 20000; ++ms) {
    if (base.next_frame(ms / 1000.0)) sent_at_s.push_back(ms / 1000.0);
  }
  // 41.216 ms per drive frame at 1 %: one every 4.1216 s.
  ASSERT_EQ(sent_at_s.size(), 5u);
  for (std::size_t i = 1; i < sent_at_s.size(); ++i)
    EXPECT_GE(sent_at_s[i] - sent_at_s[i - 1], 4.1216 - 1e-9);
}

TEST(LinkDutyCycle, FullDutyRunsAtAbout5HzAtSf7) {
  BaseLinkConfig config;
  config.lora = lora(7, 1.0);
  config.timing = lora_link_timing(config.lora->params, config.lora->policy);
  BaseLink base(testing::test_key(), config);
  RobotLinkConfig robot_config;
  robot_config.lora = config.lora;
  RobotLink robot(testing::test_key(), robot_config);
  double t_s = 0.0;
  ASSERT_TRUE(testing::join_in_process(robot, base, t_s));
  const int t0_ms = static_cast<int>(t_s * 1000.0) + 1000;
  base.set_joystick(DriveCommand{0, 50});
  int frames = 0;
  for (int ms = t0_ms; ms < t0_ms + 10000; ++ms) frames += base.next_frame(ms / 1000.0) ? 1 : 0;
  EXPECT_GE(frames, 48);  // 10 s / 206 ms = 48.5
  EXPECT_LE(frames, 49);
}

TEST(LinkDutyCycle, SettingsWhoseFramesBreakTheDwellLimitAreRefused) {
  BaseLinkConfig base;
  base.lora = lora(11, 1.0);  // a 10-byte drive frame: 577.536 ms
  try {
    BaseLink link(testing::test_key(), base);
    FAIL() << "SF11/125 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dwell"), std::string::npos) << e.what();
  }
  RobotLinkConfig robot;
  robot.lora = lora(12, 1.0);
  EXPECT_THROW(RobotLink(testing::test_key(), robot), std::invalid_argument);
  robot.lora = lora(10, 1.0);  // 22-byte telemetry: 370.688 ms, under 400
  EXPECT_NO_THROW(RobotLink(testing::test_key(), robot));
}

TEST(LinkDutyCycle, RobotDelaysAcksAndTelemetryUnderTheDutyCycle) {
  RobotLinkConfig config;
  config.robot_id = 2;
  config.lora = lora(7, 0.1);
  RobotLink robot(testing::test_key(), config, nullptr,
                  testing::counting_nonces(testing::kRobotNonce));
  // Join by hand at t = 100 s (the join request's airtime paid back long before).
  ASSERT_TRUE(robot.next_frame(0.0, Telemetry{}));  // the join request
  const auto accept = seal_join_frame(derive_join_key(testing::test_key(), 2), 2,
                                      JoinAccept{testing::kBaseNonce}, testing::kRobotNonce, 4);
  ASSERT_TRUE(robot.on_frame(accept, 100.0).result.frame);
  ASSERT_TRUE(robot.has_session());
  // Telemetry at t = 100 uses the budget: 56.576 ms / 0.1 -> next frame after 565.76 ms.
  ASSERT_TRUE(robot.next_frame(100.0, Telemetry{}));
  const auto mode =
      seal_frame(testing::session_key(2), 2, Direction::uplink, 0, ModeCommand{TeleopMode::manual});
  const auto in = robot.on_frame(mode, 100.1);
  ASSERT_TRUE(in.result.frame);
  EXPECT_FALSE(in.reply);                              // not allowed yet: queued
  EXPECT_EQ(robot.output().mode, TeleopMode::manual);  // acting does not wait for the ack
  EXPECT_FALSE(robot.next_frame(100.5, Telemetry{}));
  const auto ack = robot.next_frame(100.566, Telemetry{});
  ASSERT_TRUE(ack);
  FrameOpener base(testing::session_key(2), 2, Direction::downlink);
  const auto opened = base.open(*ack);
  ASSERT_TRUE(opened.frame) << opened.error;
  EXPECT_TRUE(std::holds_alternative<Ack>(opened.frame->message));
}

}  // namespace
}  // namespace rb5::radio
