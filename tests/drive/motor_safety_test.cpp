// Fault injection on the firmware core (issue 9): commands that outlive their sender, CONFIG
// while driving, a board that reset. Simulated time, so the bounds are exact.
#include <gtest/gtest.h>

#include <cstdint>

#include "core/motor_controller.hpp"
#include "core/protocol.hpp"
#include "simulated_board.hpp"

namespace rb5::motor {
namespace {

using testing::Board;
using testing::config_msg;
using testing::configure;
using testing::kFull;
using testing::kTickMs;
using testing::sides;

TEST(MotorController, WatchdogZeroesOutputsWithin300msPlusOneTick) {
  Board b;
  for (int i = 0; i < 50; ++i) {  // 1 s of commands at 20 Hz
    b.send(sides(8000, 8000, static_cast<std::uint16_t>(i)));
    b.run_ms(20);
  }
  ASSERT_FLOAT_EQ(b.core.outputs().duty.left, 0.8f);
  const std::uint32_t last_valid = b.now_ms;
  b.send(sides(8000, 8000, 99));
  std::uint32_t zero_at = 0;
  float previous = 1.0f;
  while (b.now_ms < last_valid + 1000) {
    b.tick();
    const float d = b.core.outputs().duty.left;
    EXPECT_LE(d, previous + 1e-6f);  // fades, never jumps back up
    previous = d;
    if (zero_at == 0 && b.all_zero()) zero_at = b.now_ms;
  }
  ASSERT_NE(zero_at, 0u);
  EXPECT_LE(zero_at - last_valid, 300u + kTickMs);
  EXPECT_GE(zero_at - last_valid, 200u);  // not before the fade window
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
  EXPECT_EQ(b.core.watchdog_trips(), 1u);
  Event e;
  bool saw = false;
  while (b.core.pop_event(e)) {
    if (e.type == Event::Type::kWatchdogStop) {
      saw = true;
      EXPECT_GE(e.ms_since_last_valid, 300u);
      EXPECT_LE(e.ms_since_last_valid, 300u + kTickMs);
    }
  }
  EXPECT_TRUE(saw);
  // A heartbeat does not restart the motors: a new drive command is needed.
  Message hb;
  hb.type = MessageType::kHeartbeat;
  hb.heartbeat.command_seq = 99;
  b.send(hb);
  b.run_ms(100);
  EXPECT_TRUE(b.all_zero());
  b.send(sides(1000, 1000, 100));
  b.run_ms(100);
  EXPECT_FALSE(b.all_zero());
}

TEST(MotorController, HeartbeatsNeverExtendADriveCommand) {
  // Issue 9: a live link thread behind a hung planner sent heartbeats naming the command in
  // force, and the board drove on forever. Now a command lives watchdog_ms from its arrival.
  Board b;
  b.send(sides(3000, 3000, 5));
  const std::uint32_t sent_at = b.now_ms;
  std::uint32_t zero_at = 0;
  for (int i = 0; i < 50; ++i) {  // 1 s of heartbeats naming command 5
    Message hb;
    hb.type = MessageType::kHeartbeat;
    hb.heartbeat.command_seq = 5;
    b.send(hb);
    b.run_ms(20);
    if (zero_at == 0 && b.all_zero()) zero_at = b.now_ms;
  }
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
  EXPECT_TRUE(b.all_zero());
  ASSERT_NE(zero_at, 0u);
  EXPECT_LE(zero_at - sent_at, 300u + 2 * kTickMs);  // checked every 20 ms here
  EXPECT_EQ(b.core.heartbeats(), 50u);
  EXPECT_EQ(b.core.watchdog_trips(), 1u);
}

TEST(MotorController, CoastsWhenIdleBrakesOnStopAndExpiry) {
  Board b;
  b.run_ms(50);
  EXPECT_TRUE(b.all_pwm(0, 0));  // idle since boot: coast (the DRV8871 may sleep)
  b.send(sides(5000, 5000));
  b.run_ms(100);
  Message stop;
  stop.type = MessageType::kStop;
  stop.stop.immediate = true;
  b.send(stop);
  b.tick();
  EXPECT_TRUE(b.all_pwm(kFull, kFull));  // STOP holds the robot on a slope
  b.send(sides(5000, 5000));
  b.run_ms(400);  // no refresh: the command expires
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
  EXPECT_TRUE(b.all_pwm(kFull, kFull));
}

TEST(MotorController, ConfigWhileDrivingDoesNotExtendTheRunningCommand) {
  Board b;
  b.send(sides(5000, 5000, 1));
  const std::uint32_t sent_at = b.now_ms;
  b.run_ms(50);
  Config longer;
  longer.watchdog_ms = 1000;
  b.send(config_msg(longer));
  std::uint32_t zero_at = 0;
  while (b.now_ms < sent_at + 1200 && zero_at == 0) {
    b.tick();
    if (b.all_zero()) zero_at = b.now_ms;
  }
  ASSERT_NE(zero_at, 0u);
  EXPECT_LE(zero_at - sent_at, 300u + kTickMs);  // the lifetime it arrived with
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
  // The next command lives by the new configuration.
  b.send(sides(5000, 5000, 2));
  b.run_ms(800);
  EXPECT_EQ(b.core.mode(), Mode::kSides);
  b.run_ms(300);
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
}

TEST(MotorController, ConfigWhileDrivingAppliesNewLimitsOnlyToNewCommands) {
  Board b;
  Message v;
  v.type = MessageType::kDriveVelocity;
  v.velocity = {600, 0};  // clamped to 500 mm/s by default: 500/600 duty
  b.send(v);
  b.run_ms(100);
  EXPECT_EQ(b.core.status().target_left, 8333);
  Config faster;
  faster.max_speed_mmps = 600;
  b.send(config_msg(faster));
  b.run_ms(10);
  EXPECT_EQ(b.core.status().target_left, 8333);  // the running command keeps its limits
  b.send(v);                                     // the next one (50 ms later, say) takes them
  b.tick();
  EXPECT_EQ(b.core.status().target_left, 10000);
  EXPECT_LT(b.core.outputs().duty.left, 0.85f);  // and the output ramps into it
}

TEST(MotorController, DirectionChangeWhileMovingIsRefused) {
  Board b;
  for (int i = 0; i < 20; ++i) {
    b.send(sides(6000, 6000, static_cast<std::uint16_t>(i)));
    b.run_ms(20);
  }
  const PwmPair before = b.core.outputs().pwm[0];
  Config flipped;
  flipped.invert_mask = 0x3F;  // driver 0 reversed, as well as the right set
  flipped.session = 9;
  b.send(config_msg(flipped));
  b.send(sides(6000, 6000, 50));
  b.tick();
  EXPECT_EQ(b.core.outputs().pwm[0], before);  // not reversed
  Status s = b.core.status();
  EXPECT_EQ(s.config_generation, 1);  // only the Board's own
  EXPECT_EQ(s.configs_rejected, 1);
  EXPECT_EQ(s.config_reject, ConfigReject::kDirectionWhileMoving);
  EXPECT_EQ(s.config_session, 0);
  bool saw_reject = false;
  Event e;
  while (b.core.pop_event(e)) saw_reject |= e.type == Event::Type::kConfigRejected;
  EXPECT_TRUE(saw_reject);
  // An encoder sign is a direction too.
  Config encoder = Config{};
  encoder.encoder_invert_mask = 0;
  b.send(config_msg(encoder));
  EXPECT_EQ(b.core.status().configs_rejected, 2);

  // Still moving while the STOP ramps down: refused; once at rest: accepted.
  Message stop;
  stop.type = MessageType::kStop;
  b.send(stop);
  b.tick();
  b.send(config_msg(flipped));
  EXPECT_EQ(b.core.status().configs_rejected, 3);
  b.run_ms(400);
  ASSERT_TRUE(b.all_zero());
  b.send(config_msg(flipped));
  s = b.core.status();
  EXPECT_EQ(s.config_generation, 2);
  EXPECT_EQ(s.config_reject, ConfigReject::kNone);
  EXPECT_EQ(s.config_session, 9);
  b.send(sides(6000, 6000, 60));
  b.run_ms(100);
  EXPECT_LT(b.core.outputs().pwm[0].in1, kFull);  // driver 0 now runs the other way
  EXPECT_EQ(b.core.outputs().pwm[0].in2, kFull);
}

TEST(MotorController, ABootedBoardReportsSessionZero) {
  Board b;
  b.tick();
  EXPECT_EQ(b.core.status().config_session, 0);
  Config c;
  c.session = 0x1234;
  b.send(config_msg(c));
  b.tick();
  EXPECT_EQ(b.core.status().config_session, 0x1234);
  Board rebooted(false);  // a reset: back to the boot defaults, which say so
  rebooted.tick();
  EXPECT_EQ(rebooted.core.status().config_session, 0);
}

TEST(MotorController, DrivesOnlyAfterAConfigSinceBoot) {
  // A board that reset behind an open UART must not drive the host's next frame on its boot
  // defaults before the host has noticed the reset and configured it again.
  Board b(false);
  for (int i = 0; i < 10; ++i) {
    b.send(sides(5000, 5000, static_cast<std::uint16_t>(i)));
    b.run_ms(20);
  }
  EXPECT_EQ(b.core.mode(), Mode::kIdle);
  EXPECT_TRUE(b.all_pwm(0, 0));
  EXPECT_EQ(b.core.drives_unconfigured(), 10u);
  Message stop;  // stopping needs no configuration
  stop.type = MessageType::kStop;
  b.send(stop);
  EXPECT_EQ(b.core.mode(), Mode::kStopped);
  configure(b.core);
  b.send(sides(5000, 5000, 20));
  b.run_ms(20);
  EXPECT_EQ(b.core.mode(), Mode::kSides);
  EXPECT_FALSE(b.all_zero());
}

}  // namespace
}  // namespace rb5::motor
