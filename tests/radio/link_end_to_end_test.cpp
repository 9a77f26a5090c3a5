// End to end: base station and robot, each an RN2903 driver on a real pseudo-terminal (on a
// RadioWorker thread), talking through two emulated modules and the simulated channel, with the
// real protocol on both ends; everything on a simulated clock (ManualClock with the radio
// threads' holds, EmulatedRadioPair), so that the figures are simulated time, whatever the
// machine's load. Fast settings (SF7 / 500 kHz: a drive frame is 10.3 ms on air).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <memory>

#include "common/clock.hpp"
#include "link_harness.hpp"
#include "radio/base_link.hpp"
#include "radio/emulated_radio_pair.hpp"
#include "radio/robot_link.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;
using testing::test_key;

constexpr std::uint8_t kRobot = 3;
/// The loop period of both ends (and the clock's step) [s].
constexpr double kStepS = 0.005;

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
    EmulatedRadioPairConfig pair;
    pair.channel = channel;
    pair.driver.lora = fast_lora();
    // Simulated time: the serial exchanges take none, so these only guard a silent module.
    pair.driver.reply_timeout = 1000ms;
    pair.driver.reset_timeout = 3000ms;
    radios_ = std::make_unique<EmulatedRadioPair>(clock_, pair);
    epoch_ = clock_.now();
    RobotLinkConfig robot;
    robot.robot_id = kRobot;
    robot.teleop.link_timeout_s = link_timeout_s;
    robot.telemetry_interval_s = telemetry_interval_s;
    robot.lora = LoraAirtime{fast_lora(), TxPolicy{}};
    robot.security.join_interval_s = 0.2;  // fast retries when a join frame meets half duplex
    robot_ = std::make_unique<RobotLink>(test_key(), robot, nullptr,
                                         testing::counting_nonces(testing::kRobotNonce));
    BaseLinkConfig base;
    base.robot_id = kRobot;
    base.timing = lora_link_timing(fast_lora(), TxPolicy{});
    base.command_lifetime_s = std::min(2.5, 0.8 * link_timeout_s);
    base.lora = LoraAirtime{fast_lora(), TxPolicy{}};
    base.security.join_interval_s = 0.2;
    base.ack_telemetry = base_acks_telemetry_;
    base_ =
        std::make_unique<BaseLink>(test_key(), base, testing::counting_nonces(testing::kBaseNonce));
    // The robot joins first (its join request goes out at once); the session's first telemetry
    // confirms it (30 % loss: retries).
    ASSERT_TRUE(run_until([&] { return base_->has_session(); }, 8.0));
    ASSERT_TRUE(run_until([&] { return robot_->stats().telemetry_sent >= 1; }, 8.0));
    run_for(0.03);  // that frame ends before frames are injected (half duplex)
  }
  void TearDown() override {
    if (radios_) radios_->stop();
    std::printf("%.2f s simulated in %ld steps, %d hold limits hit\n", now_s(), steps_,
                hold_limits_hit_);
  }
  double now_s() const { return std::chrono::duration<double>(clock_.now() - epoch_).count(); }
  /// One loop period: the clock moves (the modules act), then the robot's loop body, then the
  /// base station's, each reading the frames that arrived by now.
  void step() {
    ++steps_;
    if (!radios_->advance_to(epoch_ + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(steps_ * kStepS))))
      ++hold_limits_hit_;
    robot_step(now_s());
    base_step(now_s());
  }
  /// Steps until `condition` or `max_s` of simulated time; false on the limit.
  bool run_until(const std::function<bool()>& condition, double max_s) {
    const double end_s = now_s() + max_s;
    while (now_s() < end_s) {
      if (condition()) return true;
      step();
    }
    return condition();
  }
  void run_for(double s) {
    run_until([] { return false; }, s);
  }
  void robot_step(double now) {
    RadioWorker& radio = radios_->robot();
    while (auto received = radio.receive(0ms)) {
      if (auto reply = testing::robot_take_frame(*robot_, radio, *received, now, record_))
        radio.send(*reply);
    }
    robot_->update(now);
    if (auto frame = robot_->next_frame(now, testing::robot_test_status())) radio.send(*frame);
  }
  void base_step(double now) {
    RadioWorker& radio = radios_->base();
    if (auto frame = base_->next_frame(now)) radio.send(*frame);
    while (auto received = radio.receive(0ms)) {
      auto in = base_->on_frame(received->bytes, now);
      if (in.reply) radio.send(*in.reply);
    }
  }
  const TeleopOutput& output() const { return robot_->output(); }
  /// Frames the robot accepted other than acks (the base station acks telemetry: a keep-alive).
  std::size_t accepted_except_acks() const {
    return static_cast<std::size_t>(
        std::count_if(record_.accepted.begin(), record_.accepted.end(),
                      [](const Message& m) { return !std::holds_alternative<Ack>(m); }));
  }
  /// Sends raw bytes from the base station's module until the robot has processed them
  /// (accepted or rejected). A frame that started while the robot was not listening (half
  /// duplex) never arrived, so sending it again is not a replay.
  void inject(const std::vector<std::uint8_t>& frame) {
    auto processed = [&] { return accepted_except_acks() + record_.rejections.size(); };
    const std::size_t before = processed();
    for (int attempt = 0; attempt < 5; ++attempt) {
      ASSERT_TRUE(radios_->base().send(frame));
      if (run_until([&] { return processed() > before; }, 0.3)) return;
    }
    FAIL() << "the robot never heard the injected frame";
  }

  bool base_acks_telemetry_ = true;  ///< BaseLinkConfig::ack_telemetry for start()
  ManualClock clock_;
  Clock::time_point epoch_;
  long steps_ = 0;
  int hold_limits_hit_ = 0;  ///< steps whose wait for the radio threads hit its wall guard
  std::unique_ptr<EmulatedRadioPair> radios_;
  std::unique_ptr<RobotLink> robot_;
  std::unique_ptr<BaseLink> base_;
  testing::RobotRecord record_;
};

TEST_F(LinkOverEmulators, CommandsArriveAndAct) {
  start(ChannelConfig{});
  base_->send_command(ModeCommand{TeleopMode::manual});
  std::vector<DeliveryReport> reports;
  ASSERT_TRUE(run_until(
      [&] {
        for (auto& r : base_->take_reports()) reports.push_back(r);
        return !reports.empty();
      },
      2.0));
  EXPECT_TRUE(reports[0].delivered);
  EXPECT_EQ(reports[0].status, AckStatus::accepted);
  base_->set_joystick(DriveCommand{-50, 80});  // half right, 80 % ahead
  ASSERT_TRUE(run_until([&] { return output().command.linear_mps > 0; }, 2.0));
  const auto driving = output();
  EXPECT_EQ(driving.mode, TeleopMode::manual);
  EXPECT_DOUBLE_EQ(driving.command.linear_mps, 0.4);     // 0.8 * 0.5 m/s
  EXPECT_DOUBLE_EQ(driving.command.angular_radps, 0.4);  // -(-0.5) * 0.8 rad/s
  // Joystick released: no more drive frames, the robot stops 1 s after the last one.
  base_->set_joystick(std::nullopt);
  const double released_s = now_s();
  ASSERT_TRUE(run_until([&] { return output().command == WheelCommand{}; }, 2.0));
  const double stop_after_s = now_s() - released_s;
  std::printf("joystick released: command zero %.3f s later (simulated)\n", stop_after_s);
  // drive_timeout_s (1 s) after the last drive frame, sent at most one drive period before.
  EXPECT_GT(stop_after_s, 0.8);
  EXPECT_LT(stop_after_s, 1.0 + 2 * kStepS + 1e-9);
  EXPECT_EQ(output().mode, TeleopMode::manual);
  // Telemetry reached the base station with the robot's mode.
  ASSERT_TRUE(run_until([&] { return base_->telemetry().has_value(); }, 2.0));
  EXPECT_EQ(base_->telemetry()->battery_percent, 80);
  ASSERT_TRUE(run_until([&] { return base_->telemetry()->mode == TeleopMode::manual; }, 2.0));
  EXPECT_LT(base_->telemetry()->uplink_rssi_dbm, 0);  // the emulator's path-loss model
  // Hand back: autonomy again.
  base_->send_command(HandBack{});
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::autonomous; }, 2.0));
  EXPECT_TRUE(output().autonomy_drives);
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
  ASSERT_TRUE(run_until([&] { return record_.rejections.size() == good.size(); }, 2.0))
      << record_.rejections.size();
  EXPECT_EQ(accepted_except_acks(), 0u);
  EXPECT_EQ(output().mode, TeleopMode::hold);  // boot mode: the e-stop never took effect
  EXPECT_FALSE(output().estop_latched);
  EXPECT_EQ(robot_->stats().acks_sent, 0);
  for (const auto& error : record_.rejection_errors) EXPECT_FALSE(error.empty());
  // The untampered frame does act.
  inject(good);
  ASSERT_TRUE(run_until([&] { return output().estop_latched; }, 2.0));
}

TEST_F(LinkOverEmulators, ReplaysAndOldCountersAreRejected) {
  start(ChannelConfig{}, 3.0, 60.0);
  const auto manual = seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 500,
                                 ModeCommand{TeleopMode::manual});
  inject(manual);
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::manual; }, 2.0));
  inject(seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 501,
                    ModeCommand{TeleopMode::hold}));
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::hold; }, 2.0));
  // An attacker who recorded the "manual" frame replays it: rejected, the robot stays in hold.
  inject(manual);
  // A frame with a counter far below the window (e.g. from an earlier session).
  inject(seal_frame(testing::session_key(kRobot), kRobot, Direction::uplink, 400,
                    ModeCommand{TeleopMode::manual}));
  ASSERT_TRUE(run_until([&] { return record_.rejections.size() == 2; }, 2.0));
  EXPECT_EQ(record_.rejections[0], RejectReason::replay);
  EXPECT_EQ(record_.rejections[1], RejectReason::too_old);
  EXPECT_EQ(output().mode, TeleopMode::hold);
  EXPECT_EQ(accepted_except_acks(), 2u);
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
  ASSERT_TRUE(run_until(
      [&] {
        for (auto& r : base_->take_reports()) reports.push_back(r);
        return reports.size() == changes.size();
      },
      15.0))
      << reports.size() << " of " << changes.size() << " completed";
  int retries = 0;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    EXPECT_TRUE(reports[i].delivered) << describe(changes[i]);
    EXPECT_EQ(reports[i].status, AckStatus::accepted) << describe(changes[i]);
    EXPECT_EQ(encode_payload(reports[i].message), encode_payload(changes[i]));
    retries += reports[i].attempts - 1;
  }
  std::printf(
      "30 %% loss: %zu mode changes delivered in %.2f s (simulated), %d retries, %d hold limits\n",
      changes.size(), now_s(), retries, hold_limits_hit_);
  EXPECT_GT(retries, 0) << "30 % loss should have cost some retries";
  // The robot saw the changes in order (repeats of one change, when an ack was lost, are
  // harmless: each change is idempotent).
  std::vector<Message> seen;
  for (const auto& m : record_.accepted) {
    if (std::holds_alternative<DriveCommand>(m) || std::holds_alternative<Ack>(m)) continue;
    if (seen.empty() || encode_payload(seen.back()) != encode_payload(m) ||
        message_type(seen.back()) != message_type(m))
      seen.push_back(m);
  }
  ASSERT_EQ(seen.size(), changes.size());
  for (std::size_t i = 0; i < changes.size(); ++i)
    EXPECT_EQ(message_type(seen[i]), message_type(changes[i])) << i;
  EXPECT_EQ(output().mode, TeleopMode::hold);
}

TEST_F(LinkOverEmulators, LinkLossInManualModeLeadsToHold) {
  start(ChannelConfig{}, 1.5);
  base_->send_command(ModeCommand{TeleopMode::manual});
  base_->set_joystick(DriveCommand{0, 100});
  ASSERT_TRUE(run_until([&] { return output().command.linear_mps > 0; }, 2.0));
  radios_->host().with_channel(
      [](SimulatedChannel& c) { c.set_loss_probability(1.0); });  // out of range
  const double lost_s = now_s();
  auto since = [&] { return now_s() - lost_s; };
  // The joystick is still held at the base: frames go out but none arrive.
  ASSERT_TRUE(run_until([&] { return output().command == WheelCommand{}; }, 2.0));
  std::printf("link lost: command zero after %.3f s", since());
  EXPECT_LT(since(), 1.0 + 2 * kStepS + 1e-9);  // stopped by the 1 s drive expiry
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::hold; }, 3.0));
  std::printf(", hold after %.3f s (simulated)\n", since());
  EXPECT_GT(since(), 1.2);
  EXPECT_LT(since(), 1.5 + 2 * kStepS + 1e-9);  // 1.5 s link timeout
  // The link comes back with the joystick still held: the robot stays in hold.
  radios_->host().with_channel([](SimulatedChannel& c) { c.set_loss_probability(0.0); });
  run_for(0.4);
  EXPECT_EQ(output().mode, TeleopMode::hold);
  EXPECT_EQ(output().command, WheelCommand{});
}

TEST_F(LinkOverEmulators, HelpRequestReachesTheBaseStation) {
  start(ChannelConfig{}, 3.0, 60.0);
  robot_->request_help(HelpRequest{HelpReason::stuck, 12.5, -3.0});
  std::vector<HelpRequest> help;
  ASSERT_TRUE(run_until(
      [&] {
        for (auto& h : base_->take_help_requests()) help.push_back(h);
        return !help.empty();
      },
      2.0));
  EXPECT_EQ(help[0].reason, HelpReason::stuck);
  EXPECT_NEAR(help[0].x_m, 12.5, 0.01);
  EXPECT_NEAR(help[0].y_m, -3.0, 0.01);
}

// A lost link in autonomy (the base station sends no commands then): the base station acks
// telemetry, so the robot's link goes quiet after RobotLinkConfig::quiet_after_telemetry (3)
// telemetry frames without an answer, and clears at the first authentic frame after the outage;
// never on a good link. Telemetry every 0.5 s here.
TEST_F(LinkOverEmulators, AnOutageInAutonomyMakesTheLinkQuietUntilTheBaseIsHeardAgain) {
  start(ChannelConfig{}, 3.0, 0.5);
  base_->send_command(ModeCommand{TeleopMode::autonomous});
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::autonomous; }, 2.0));
  int quiet_steps = 0;
  run_until(
      [&] {
        quiet_steps += robot_->quiet() ? 1 : 0;
        return false;
      },
      20.0);
  EXPECT_EQ(quiet_steps, 0) << "a good link went quiet";
  EXPECT_GE(robot_->stats().telemetry_acks_heard, 30);  // 40 sent in 20 s
  radios_->host().with_channel([](SimulatedChannel& c) { c.set_loss_probability(1.0); });
  const double lost_s = now_s();
  ASSERT_TRUE(run_until([&] { return robot_->quiet(); }, 5.0)) << "the outage never showed";
  const double noticed_s = now_s() - lost_s;
  EXPECT_EQ(output().mode, TeleopMode::autonomous);  // autonomy goes on
  run_for(2.0);
  radios_->host().with_channel([](SimulatedChannel& c) { c.set_loss_probability(0.0); });
  const double back_s = now_s();
  ASSERT_TRUE(run_until([&] { return !robot_->quiet(); }, 3.0)) << "the link never came back";
  std::printf(
      "outage in autonomy: link quiet %.2f s after it began (3 telemetry frames of 0.5 s "
      "unanswered), clear %.2f s after it ended; %d telemetry acks heard\n",
      noticed_s, now_s() - back_s, robot_->stats().telemetry_acks_heard);
  EXPECT_GT(noticed_s, 2 * 0.5);        // not before the third frame went unanswered
  EXPECT_LT(noticed_s, 3 * 0.5 + 0.5);  // the third frame after the last answer
}

// A base station that never acks telemetry (BaseLinkConfig::ack_telemetry false, an older one):
// the robot cannot tell an outage from a quiet base station, and raises nothing.
TEST_F(LinkOverEmulators, WithoutTelemetryAcksTheLinkNeverCountsAsQuiet) {
  base_acks_telemetry_ = false;
  start(ChannelConfig{}, 3.0, 0.5);
  base_->send_command(ModeCommand{TeleopMode::autonomous});
  ASSERT_TRUE(run_until([&] { return output().mode == TeleopMode::autonomous; }, 2.0));
  run_for(5.0);
  EXPECT_GE(robot_->unanswered_telemetry(), 5);
  EXPECT_FALSE(robot_->quiet());
  EXPECT_EQ(robot_->stats().telemetry_acks_heard, 0);
  EXPECT_EQ(base_->stats().telemetry_acks_sent, 0);
}

}  // namespace
}  // namespace rb5::radio
