#include "radio/tx_scheduler.hpp"

#include <gtest/gtest.h>

#include "radio/frame.hpp"
#include "radio/reliable_sender.hpp"

namespace rb5::radio {
namespace {

TEST(TxScheduler, DriveRateFollowsTheAirtime) {
  LoraParams sf7;
  // 10-byte drive frame: 41.216 ms; 20 % of the channel -> 206 ms, about 5 Hz.
  EXPECT_NEAR(drive_interval_ms(sf7, TxPolicy{}), 206.08, 1e-9);
  TxPolicy one_percent;
  one_percent.duty_cycle = 0.01;
  EXPECT_NEAR(drive_interval_ms(sf7, one_percent), 4121.6, 1e-6);
  LoraParams sf10;
  sf10.spreading_factor = 10;
  EXPECT_GT(drive_interval_ms(sf10, TxPolicy{}), 1000.0);  // slower than the 1 s drive expiry
}

TEST(TxScheduler, EnforcesDwellAndDutyCycle) {
  LoraParams sf7;
  TxPolicy policy;
  policy.duty_cycle = 0.1;
  TxScheduler s(sf7, policy);
  EXPECT_TRUE(s.can_send(0.0, 10));
  s.record(0.0, 10);  // 41.216 ms on air -> next start 412.16 ms later
  EXPECT_FALSE(s.can_send(400.0, 10));
  EXPECT_TRUE(s.can_send(412.2, 10));
  LoraParams sf12;
  sf12.spreading_factor = 12;
  TxScheduler slow(sf12, TxPolicy{});
  EXPECT_FALSE(slow.fits_dwell(frame_size(MessageType::drive)));  // 10 B at SF12: 991 ms
  LoraParams sf10;
  sf10.spreading_factor = 10;
  TxScheduler medium(sf10, TxPolicy{});
  EXPECT_TRUE(medium.fits_dwell(frame_size(MessageType::telemetry)));  // 21 B: under 400 ms
}

TEST(TxScheduler, AckTimeoutCoversTheRoundTrip) {
  LoraParams sf7;
  const double t = ack_timeout_ms(sf7, TxPolicy{});
  EXPECT_GT(t, airtime_ms(sf7, frame_size(MessageType::help_request)) +
                   airtime_ms(sf7, frame_size(MessageType::ack)));
  EXPECT_LT(t, 400.0);
}

TEST(ReliableSender, RetriesInOrderThenGivesUp) {
  ReliableSender s(ReliableConfig{0.5, 3});
  s.enqueue(ModeCommand{TeleopMode::manual});
  s.enqueue(HandBack{});
  ASSERT_TRUE(s.due(0.0));
  s.sent(100, 0.0);
  EXPECT_FALSE(s.due(0.4));
  ASSERT_TRUE(s.due(0.5));  // retry with a new counter
  s.sent(101, 0.5);
  EXPECT_FALSE(s.on_ack(Ack{99, AckStatus::accepted}));         // not ours
  const auto report = s.on_ack(Ack{100, AckStatus::accepted});  // ack of the first attempt
  ASSERT_TRUE(report);
  EXPECT_TRUE(report->delivered);
  EXPECT_EQ(report->attempts, 2);
  const auto next = s.due(0.6);
  ASSERT_TRUE(next);
  EXPECT_TRUE(std::holds_alternative<HandBack>(*next));
  s.sent(102, 0.6);
  s.due(1.1);
  s.sent(103, 1.1);
  s.due(1.6);
  s.sent(104, 1.6);
  EXPECT_FALSE(s.due(2.1));  // three attempts made: given up
  const auto failures = s.take_failures();
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_FALSE(failures[0].delivered);
  EXPECT_TRUE(s.idle());
}

}  // namespace
}  // namespace rb5::radio

namespace rb5::radio {
namespace {

TEST(ReliableSender, GivesUpOnStaleMessagesAfterMaxAge) {
  ReliableSender s(ReliableConfig{0.1, 100, 1.0});
  s.enqueue(ModeCommand{TeleopMode::manual});
  double t = 0.0;
  int attempts = 0;
  for (; t < 3.0; t += 0.01) {
    if (s.due(t)) {
      s.sent(static_cast<std::uint32_t>(attempts), t);
      ++attempts;
    }
  }
  EXPECT_TRUE(s.idle());
  const auto failures = s.take_failures();
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_LE(attempts, 11);  // 1 s / 0.1 s + the first
  EXPECT_GE(attempts, 10);
}

}  // namespace
}  // namespace rb5::radio
