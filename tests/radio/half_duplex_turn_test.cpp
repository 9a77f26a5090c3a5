// Half duplex (issue 12): a LoRa radio hears nothing while it transmits, so the two ends of the
// link must not talk over each other. The base station leaves the robot a turn after each of its
// frames; the robot answers, and sends its own frames, in that turn. In simulated time, pure.
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "radio/airtime.hpp"
#include "radio/base_link.hpp"
#include "radio/robot_link.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

constexpr double kTurnaroundMs = 30.0;  // TxPolicy{}.turnaround_ms

TEST(TxSchedulerTurn, AFrameWithAnAnswerLeavesThePeerItsTurn) {
  const LoraParams sf7;
  TxScheduler s(sf7, TxPolicy{});
  const std::size_t mode = frame_size(MessageType::mode), ack = frame_size(MessageType::ack);
  s.record(0.0, mode, ack);
  // Its own airtime, a turnaround, the ack's airtime, a turnaround: 41.216 + 30 + 41.216 + 30.
  const double turn_end_ms = airtime_ms(sf7, mode) + 2 * kTurnaroundMs + airtime_ms(sf7, ack);
  EXPECT_NEAR(s.answer_until_ms(), turn_end_ms, 1e-9);
  EXPECT_FALSE(s.can_send(turn_end_ms - 1.0, ack));
  EXPECT_TRUE(s.can_send(turn_end_ms, ack));
  // The answer heard early ends the turn at once.
  s.record(1000.0, mode, ack);
  EXPECT_FALSE(s.can_send(1100.0, ack));
  s.heard();
  EXPECT_TRUE(s.can_send(1100.0, ack));
  // A frame without an answer: only the duty cycle (full here) applies.
  s.record(2000.0, mode);
  EXPECT_TRUE(s.can_send(2000.0 + airtime_ms(sf7, mode), ack));
}

/// Both links at SF7/125 kHz over an in-process half-duplex channel: a frame reaches the other
/// end at the end of its time on air, unless the receiver transmitted during it.
class HalfDuplexPair : public ::testing::Test {
 protected:
  struct OnAir {
    std::vector<std::uint8_t> bytes;
    double start_ms = 0.0;
    double end_ms = 0.0;
  };
  void SetUp() override {
    LoraAirtime lora;  // SF7/125, full duty
    RobotLinkConfig r;
    r.lora = lora;
    r.telemetry_interval_s = 1.0;
    robot_.emplace(testing::test_key(), r);
    BaseLinkConfig b;
    b.lora = lora;
    b.timing = lora_link_timing(lora.params, lora.policy);
    base_.emplace(testing::test_key(), b);
    ASSERT_TRUE(testing::join_in_process(*robot_, *base_, t_s_));
    t_ms_ = static_cast<int>(t_s_ * 1000.0) + 1000;
  }
  /// Runs `ms` milliseconds; each end reacts to a frame at the millisecond after it ended.
  void run(int ms) {
    for (const int end = t_ms_ + ms; t_ms_ < end; ++t_ms_) {
      const double t = t_ms_ / 1000.0;
      deliver(base_air_, robot_air_, [&](const OnAir& f) {
        auto in = robot_->on_frame(f.bytes, t);
        if (in.reply) start(robot_air_, *in.reply);
      });
      deliver(robot_air_, base_air_, [&](const OnAir& f) {
        auto in = base_->on_frame(f.bytes, t);
        if (in.reply) start(base_air_, *in.reply);
      });
      robot_->update(t);
      if (!on_air(robot_air_))
        if (auto up = robot_->next_frame(t, Telemetry{})) start(robot_air_, *up);
      if (!on_air(base_air_))
        if (auto down = base_->next_frame(t)) start(base_air_, *down);
    }
  }
  bool on_air(const std::optional<OnAir>& air) const { return air && air->end_ms > t_ms_; }
  void start(std::optional<OnAir>& air, const std::vector<std::uint8_t>& bytes) {
    if (on_air(air)) {
      ++refused_;  // the radio is busy: the link handed over a frame it could not send
      return;
    }
    ++sent_;
    air = OnAir{bytes, static_cast<double>(t_ms_), t_ms_ + airtime_ms(LoraParams{}, bytes.size())};
  }
  template <class Fn>
  void deliver(std::optional<OnAir>& from, const std::optional<OnAir>& to, Fn&& receive) {
    if (!from || from->end_ms > t_ms_) return;
    // Deaf while transmitting: the receiver's own frame overlapped this one.
    const bool collided = to && to->start_ms < from->end_ms && to->end_ms > from->start_ms;
    const OnAir frame = std::move(*from);
    from.reset();
    if (collided) {
      ++collisions_;
      return;
    }
    receive(frame);
  }

  std::optional<RobotLink> robot_;
  std::optional<BaseLink> base_;
  double t_s_ = 0.0;
  int t_ms_ = 0;
  std::optional<OnAir> robot_air_, base_air_;
  int sent_ = 0, refused_ = 0, collisions_ = 0;
};

TEST_F(HalfDuplexPair, ACommandsAckAndTheRobotsTelemetryFitBetweenDriveFrames) {
  // The joystick streams first. (Before it, the robot's first telemetry can meet a base station
  // frame: with nothing heard for a while, neither end knows when the other will talk.)
  base_->set_joystick(DriveCommand{0, 50});
  run(1000);
  collisions_ = 0;
  const int drive0 = base_->drive_frames_sent();
  const int telemetry0 = robot_->stats().telemetry_sent;
  std::vector<DeliveryReport> reports;
  for (int second = 0; second < 30; ++second) {
    if (second % 3 == 0) base_->send_command(ModeCommand{TeleopMode::manual});  // idempotent
    run(1000);
    for (auto& r : base_->take_reports()) reports.push_back(r);
  }
  EXPECT_EQ(collisions_, 0) << "the two ends talked over each other";
  EXPECT_EQ(refused_, 0);
  ASSERT_EQ(reports.size(), 10u);
  for (const auto& r : reports) {
    EXPECT_TRUE(r.delivered);
    EXPECT_EQ(r.attempts, 1) << "an ack was lost to half duplex";
  }
  // The joystick stream still runs at about its rate (206 ms), telemetry about every second.
  EXPECT_GE(base_->drive_frames_sent() - drive0, 130);
  EXPECT_GE(robot_->stats().telemetry_sent - telemetry0, 25);
  EXPECT_EQ(robot_->output().mode, TeleopMode::manual);
}

}  // namespace
}  // namespace rb5::radio
