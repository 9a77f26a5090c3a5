// End to end: base station and robot, each an RN2903 driver on a real pseudo-terminal, talking
// through two emulated modules and the simulated channel, with the real protocol on both ends.
// Fast settings (SF7 / 500 kHz: a drive frame is 10.3 ms on air) keep each test to a few seconds.
#include <gtest/gtest.h>

#include <memory>

#include "link_harness.hpp"
#include "radio/base_link.hpp"
#include "radio/rn2903_driver.hpp"
#include "radio/rn2903_emulator_host.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;
using testing::RobotSide;
using testing::test_key;
using testing::wait_until;

constexpr std::uint8_t kRobot = 3;

LoraParams fast_lora() {
  LoraParams p;
  p.spreading_factor = 7;
  p.bandwidth_khz = 500;
  p.frequency_hz = 915'000'000;
  return p;
}

class LinkOverEmulators : public ::testing::Test {
 protected:
  void start(ChannelConfig channel, double link_timeout_s = 3.0,
             double telemetry_interval_s = 0.5) {
    host_ = std::make_unique<Rn2903EmulatorHost>(2, channel);
    host_->start();
    for (int node = 0; node < 2; ++node) {
      ports_[node].open({host_->slave_path(node), 57600});
      Rn2903DriverConfig config;
      config.lora = fast_lora();
      config.reply_timeout = 200ms;
      drivers_[node] = std::make_unique<Rn2903Driver>(ports_[node], config);
      drivers_[node]->start();
    }
    RobotLinkConfig robot;
    robot.robot_id = kRobot;
    robot.teleop.link_timeout_s = link_timeout_s;
    robot.telemetry_interval_s = telemetry_interval_s;
    robot.lora = LoraAirtime{fast_lora(), TxPolicy{}};
    robot.security.join_interval_s = 0.2;  // fast retries when a join frame meets half duplex
    robot_ = std::make_unique<RobotSide>(*drivers_[0], test_key(), robot, epoch_,
                                         testing::counting_nonces(testing::kRobotNonce));
    robot_->start();
    BaseLinkConfig base;
    base.robot_id = kRobot;
    base.timing = lora_link_timing(fast_lora(), TxPolicy{});
    base.command_lifetime_s = std::min(2.5, 0.8 * link_timeout_s);
    base.lora = LoraAirtime{fast_lora(), TxPolicy{}};
    base.security.join_interval_s = 0.2;
    base_ =
        std::make_unique<BaseLink>(test_key(), base, testing::counting_nonces(testing::kBaseNonce));
    // The robot joins first (its join request goes out at once); the session's first telemetry
    // confirms it. Let that frame finish before frames are injected (half duplex).
    ASSERT_TRUE(run_base_until([&] { return base_->has_session(); }, 8s));  // 30 % loss: retries
    // The base has a session once it sent its accept; the robot still has to hear it (and may
    // retry its join under load) before its first telemetry goes out.
    ASSERT_TRUE(wait_until([&] { return robot_->snapshot().stats.telemetry_sent >= 1; }, 8s));
    std::this_thread::sleep_for(30ms);
  }
  void TearDown() override {
    if (robot_) robot_->stop();
    if (host_) host_->stop();
  }
  /// Runs the base station loop until `condition` or the timeout.
  bool run_base_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      testing::base_step(base(), *base_, epoch_);
      if (condition()) return true;
    }
    return condition();
  }
  Rn2903Driver& base() { return *drivers_[1]; }
  /// Sends raw bytes from the base station's module until the robot has processed them
  /// (accepted or rejected). A frame that started while the robot was not listening yet (half
  /// duplex) never arrived, so sending it again is not a replay.
  void inject(const std::vector<std::uint8_t>& frame) {
    auto processed = [&] {
      const auto snap = robot_->snapshot();
      return snap.accepted.size() + snap.rejections.size();
    };
    const std::size_t before = processed();
    for (int attempt = 0; attempt < 5; ++attempt) {
      ASSERT_EQ(base().transmit(frame), TxStatus::sent);
      if (wait_until([&] { return processed() > before; }, 300ms)) return;
    }
    FAIL() << "the robot never heard the injected frame";
  }

  std::chrono::steady_clock::time_point epoch_ = std::chrono::steady_clock::now();
  std::unique_ptr<Rn2903EmulatorHost> host_;
  SerialPort ports_[2];
  std::unique_ptr<Rn2903Driver> drivers_[2];
  std::unique_ptr<RobotSide> robot_;
  std::unique_ptr<BaseLink> base_;
};

TEST_F(LinkOverEmulators, CommandsArriveAndAct) {
  start(ChannelConfig{});
  base_->send_command(ModeCommand{TeleopMode::manual});
  std::vector<DeliveryReport> reports;
  ASSERT_TRUE(run_base_until(
      [&] {
        for (auto& r : base_->take_reports()) reports.push_back(r);
        return !reports.empty();
      },
      2s));
  EXPECT_TRUE(reports[0].delivered);
  EXPECT_EQ(reports[0].status, AckStatus::accepted);
  base_->set_joystick(DriveCommand{-50, 80});  // half right, 80 % ahead
  ASSERT_TRUE(run_base_until([&] { return robot_->snapshot().output.command.linear_mps > 0; }, 2s));
  const auto driving = robot_->snapshot().output;
  EXPECT_EQ(driving.mode, TeleopMode::manual);
  EXPECT_DOUBLE_EQ(driving.command.linear_mps, 0.4);     // 0.8 * 0.5 m/s
  EXPECT_DOUBLE_EQ(driving.command.angular_radps, 0.4);  // -(-0.5) * 0.8 rad/s
  // Joystick released: no more drive frames, the robot stops 1 s after the last one.
  base_->set_joystick(std::nullopt);
  const auto released = std::chrono::steady_clock::now();
  ASSERT_TRUE(
      run_base_until([&] { return robot_->snapshot().output.command == WheelCommand{}; }, 2s));
  const double stop_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - released).count();
  EXPECT_GT(stop_after_s, 0.8);
  EXPECT_LT(stop_after_s, 1.6);
  EXPECT_EQ(robot_->snapshot().output.mode, TeleopMode::manual);
  // Telemetry reached the base station with the robot's mode.
  ASSERT_TRUE(run_base_until([&] { return base_->telemetry().has_value(); }, 2s));
  EXPECT_EQ(base_->telemetry()->battery_percent, 80);
  ASSERT_TRUE(run_base_until([&] { return base_->telemetry()->mode == TeleopMode::manual; }, 2s));
  EXPECT_LT(base_->telemetry()->uplink_rssi_dbm, 0);  // the emulator's path-loss model
  // Hand back: autonomy again.
  base_->send_command(HandBack{});
  ASSERT_TRUE(
      run_base_until([&] { return robot_->snapshot().output.mode == TeleopMode::autonomous; }, 2s));
  EXPECT_TRUE(robot_->snapshot().output.autonomy_drives);
}

TEST_F(LinkOverEmulators, TamperedFramesAreRejectedAndDoNothing) {
  start(ChannelConfig{}, 3.0, 60.0);
  const auto good = seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 10,
                               ModeCommand{TeleopMode::emergency_stop});
  // One flipped bit in every byte position (the unit test flips every bit of a frame).
  for (std::size_t byte = 0; byte < good.size(); ++byte) {
    auto tampered = good;
    tampered[byte] ^= static_cast<std::uint8_t>(1u << (byte % 8));
    inject(tampered);
  }
  ASSERT_TRUE(wait_until([&] { return robot_->snapshot().rejections.size() == good.size(); }, 2s))
      << robot_->snapshot().rejections.size();
  const auto snap = robot_->snapshot();
  EXPECT_TRUE(snap.accepted.empty());
  EXPECT_EQ(snap.output.mode, TeleopMode::hold);  // boot mode: the e-stop never took effect
  EXPECT_FALSE(snap.output.estop_latched);
  EXPECT_EQ(snap.stats.acks_sent, 0);
  for (const auto& error : snap.rejection_errors) EXPECT_FALSE(error.empty());
  // The untampered frame does act.
  inject(good);
  ASSERT_TRUE(wait_until([&] { return robot_->snapshot().output.estop_latched; }, 2s));
}

TEST_F(LinkOverEmulators, ReplaysAndOldCountersAreRejected) {
  start(ChannelConfig{}, 3.0, 60.0);
  const auto manual = seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 500,
                                 ModeCommand{TeleopMode::manual});
  inject(manual);
  ASSERT_TRUE(wait_until([&] { return robot_->snapshot().output.mode == TeleopMode::manual; }, 2s));
  inject(seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 501,
                    ModeCommand{TeleopMode::hold}));
  ASSERT_TRUE(wait_until([&] { return robot_->snapshot().output.mode == TeleopMode::hold; }, 2s));
  // An attacker who recorded the "manual" frame replays it: rejected, the robot stays in hold.
  inject(manual);
  // A frame with a counter far below the window (e.g. from an earlier session).
  inject(seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 400,
                    ModeCommand{TeleopMode::manual}));
  ASSERT_TRUE(wait_until([&] { return robot_->snapshot().rejections.size() == 2; }, 2s));
  const auto snap = robot_->snapshot();
  EXPECT_EQ(snap.rejections[0], RejectReason::replay);
  EXPECT_EQ(snap.rejections[1], RejectReason::too_old);
  EXPECT_EQ(snap.output.mode, TeleopMode::hold);
  EXPECT_EQ(snap.accepted.size(), 2u);
}

TEST_F(LinkOverEmulators, ThirtyPercentLossStillDeliversEveryModeChange) {
  ChannelConfig lossy;
  lossy.loss_probability = 0.3;
  lossy.seed = 7;
  start(lossy);
  const std::vector<Message> changes = {
      ModeCommand{TeleopMode::manual},
      ModeCommand{TeleopMode::hold},
      ModeCommand{TeleopMode::manual},
      ModeCommand{TeleopMode::emergency_stop},
      EstopRelease{},
      ModeCommand{TeleopMode::manual},
      PositionCommand{4.0, -2.0},
      ModeCommand{TeleopMode::hold},
      HandBack{},
      ModeCommand{TeleopMode::hold},
  };
  for (const auto& m : changes) base_->send_command(m);
  std::vector<DeliveryReport> reports;
  ASSERT_TRUE(run_base_until(
      [&] {
        for (auto& r : base_->take_reports()) reports.push_back(r);
        return reports.size() == changes.size();
      },
      15s))
      << reports.size() << " of " << changes.size() << " completed";
  int retries = 0;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    EXPECT_TRUE(reports[i].delivered) << describe(changes[i]);
    EXPECT_EQ(reports[i].status, AckStatus::accepted) << describe(changes[i]);
    EXPECT_EQ(encode_payload(reports[i].message), encode_payload(changes[i]));
    retries += reports[i].attempts - 1;
  }
  EXPECT_GT(retries, 0) << "30 % loss should have cost some retries";
  // The robot saw the changes in order (repeats of one change, when an ack was lost, are
  // harmless: each change is idempotent).
  std::vector<Message> seen;
  for (const auto& m : robot_->snapshot().accepted) {
    if (std::holds_alternative<DriveCommand>(m) || std::holds_alternative<Ack>(m)) continue;
    if (seen.empty() || encode_payload(seen.back()) != encode_payload(m) ||
        message_type(seen.back()) != message_type(m))
      seen.push_back(m);
  }
  ASSERT_EQ(seen.size(), changes.size());
  for (std::size_t i = 0; i < changes.size(); ++i)
    EXPECT_EQ(message_type(seen[i]), message_type(changes[i])) << i;
  EXPECT_EQ(robot_->snapshot().output.mode, TeleopMode::hold);
}

TEST_F(LinkOverEmulators, LinkLossInManualModeLeadsToHold) {
  start(ChannelConfig{}, 1.5);
  base_->send_command(ModeCommand{TeleopMode::manual});
  base_->set_joystick(DriveCommand{0, 100});
  ASSERT_TRUE(run_base_until([&] { return robot_->snapshot().output.command.linear_mps > 0; }, 2s));
  host_->with_channel([](SimulatedChannel& c) { c.set_loss_probability(1.0); });  // out of range
  const auto lost = std::chrono::steady_clock::now();
  auto since = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - lost).count();
  };
  // The joystick is still held at the base: frames go out but none arrive.
  ASSERT_TRUE(
      run_base_until([&] { return robot_->snapshot().output.command == WheelCommand{}; }, 2s));
  EXPECT_LT(since(), 1.45);  // stopped by the 1 s drive expiry
  ASSERT_TRUE(
      run_base_until([&] { return robot_->snapshot().output.mode == TeleopMode::hold; }, 3s));
  EXPECT_GT(since(), 1.2);
  EXPECT_LT(since(), 2.6);  // 1.5 s link timeout
  // The link comes back with the joystick still held: the robot stays in hold.
  host_->with_channel([](SimulatedChannel& c) { c.set_loss_probability(0.0); });
  run_base_until([] { return false; }, 400ms);
  EXPECT_EQ(robot_->snapshot().output.mode, TeleopMode::hold);
  EXPECT_EQ(robot_->snapshot().output.command, WheelCommand{});
}

TEST_F(LinkOverEmulators, HelpRequestReachesTheBaseStation) {
  start(ChannelConfig{}, 3.0, 60.0);
  robot_->request_help(HelpRequest{HelpReason::stuck, 12.5, -3.0});
  std::vector<HelpRequest> help;
  ASSERT_TRUE(run_base_until(
      [&] {
        for (auto& h : base_->take_help_requests()) help.push_back(h);
        return !help.empty();
      },
      2s));
  EXPECT_EQ(help[0].reason, HelpReason::stuck);
  EXPECT_NEAR(help[0].x_m, 12.5, 0.01);
  EXPECT_NEAR(help[0].y_m, -3.0, 0.01);
}

}  // namespace
}  // namespace rb5::radio
