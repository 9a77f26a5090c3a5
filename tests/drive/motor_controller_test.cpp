// The firmware core in simulated time: commands, ramp, mixing, watchdog, rejection of garbage,
// STATUS rate. No serial device: bytes go straight into receive().
#include "core/motor_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/protocol.hpp"
#include "core/quadrature_decoder.hpp"
#include "core/status_led.hpp"
#include "simulated_board.hpp"

namespace rb5::motor {
namespace {

using testing::Board;
using testing::config_msg;
using testing::configure;
using testing::kFull;
using testing::kTickMs;
using testing::sides;
using testing::wire;

TEST(MotorController, IdleAtBootOutputsZero) {
  Board b;
  b.run_ms(1000);
  EXPECT_EQ(b.core.mode(), Mode::kIdle);
  EXPECT_TRUE(b.all_zero());
  EXPECT_EQ(b.core.watchdog_trips(), 0u);
}

TEST(MotorController, SidesCommandRampsAndMapsToSixDrivers) {
  Board b;
  b.tick();  // the board has been running
  b.send(sides(5000, -5000));
  b.tick();  // 10 ms at 2.0/s: at most 0.02
  EXPECT_NEAR(b.core.outputs().duty.left, 0.02f, 1e-6f);
  EXPECT_NEAR(b.core.outputs().duty.right, -0.02f, 1e-6f);
  for (int i = 0; i < 15; ++i) {
    b.send(sides(5000, -5000));  // keep-alive
    b.run_ms(20);
  }
  EXPECT_FLOAT_EQ(b.core.outputs().duty.left, 0.5f);
  EXPECT_FLOAT_EQ(b.core.outputs().duty.right, -0.5f);
  const auto& pwm = b.core.outputs().pwm;
  for (int i = 0; i < 3; ++i) {
    // Left forward, slow decay: IN1 high, IN2 brakes half of each period.
    EXPECT_EQ(pwm[static_cast<std::size_t>(i)].in1, kFull) << i;
    EXPECT_EQ(pwm[static_cast<std::size_t>(i)].in2, 2048) << i;
    // Right side backwards, but its drivers are inverted by default (mirrored motors): the
    // same input pattern as the left side's forward.
    EXPECT_EQ(pwm[static_cast<std::size_t>(i + 3)].in1, kFull) << i;
    EXPECT_EQ(pwm[static_cast<std::size_t>(i + 3)].in2, 2048) << i;
  }
}

TEST(MotorController, SlowDecayDutyIsTheDriveShareOfEachPeriod) {
  const DriverPwm full = to_driver_pwm({1.0f, -1.0f}, 0, kFull, ZeroDuty::kBrake);
  EXPECT_EQ(full[0], (PwmPair{kFull, 0}));  // forward: IN1 high, IN2 low all the time
  EXPECT_EQ(full[3], (PwmPair{0, kFull}));  // reverse
  const DriverPwm quarter = to_driver_pwm({0.25f, -0.25f}, 0, kFull, ZeroDuty::kBrake);
  EXPECT_EQ(quarter[0], (PwmPair{kFull, 3072}));  // 75 % of the period braking
  EXPECT_EQ(quarter[3], (PwmPair{3072, kFull}));
  const DriverPwm brake = to_driver_pwm({0.0f, 0.0f}, 0, kFull, ZeroDuty::kBrake);
  EXPECT_EQ(brake[0], (PwmPair{kFull, kFull}));
  const DriverPwm coast = to_driver_pwm({0.0f, 0.0f}, 0, kFull, ZeroDuty::kCoast);
  EXPECT_EQ(coast[0], (PwmPair{0, 0}));
  // Coasting is only for zero duty: a small duty still drives in slow decay.
  EXPECT_EQ(to_driver_pwm({0.5f, 0.5f}, 0, kFull, ZeroDuty::kCoast)[0], (PwmPair{kFull, 2048}));
}

TEST(MotorController, VelocityIsMixedClampedAndScaled) {
  Config c;  // 650 mm track, 600 mm/s at full duty, limits 500 mm/s, 800 mrad/s
  SideDuty d = mix_velocity({300, 0}, c);
  EXPECT_FLOAT_EQ(d.left, 0.5f);
  EXPECT_FLOAT_EQ(d.right, 0.5f);
  d = mix_velocity({0, 400}, c);  // 0.4 rad/s * 0.325 m = 0.13 m/s per side
  EXPECT_NEAR(d.left, -0.13f / 0.6f, 1e-5f);
  EXPECT_NEAR(d.right, 0.13f / 0.6f, 1e-5f);
  d = mix_velocity({2000, 0}, c);  // clamped to 500 mm/s
  EXPECT_NEAR(d.left, 500.0f / 600.0f, 1e-5f);
  d = mix_velocity({500, 800}, c);  // right side would exceed 1: both scaled, ratio kept
  EXPECT_FLOAT_EQ(d.right, 1.0f);
  EXPECT_NEAR(d.left / d.right, (500.0f - 260.0f) / (500.0f + 260.0f), 1e-5f);
}

TEST(MotorController, InvertMaskReversesSingleDrivers) {
  const DriverPwm pwm = to_driver_pwm({0.25f, 0.25f}, 0b000100, 4000, ZeroDuty::kBrake);
  EXPECT_EQ(pwm[1], (PwmPair{4000, 3000}));
  EXPECT_EQ(pwm[2], (PwmPair{3000, 4000}));
}

TEST(MotorController, StopRampsOrCutsImmediately) {
  Board b;
  for (int i = 0; i < 30; ++i) {
    b.send(sides(6000, 6000));
    b.run_ms(20);
  }
  Message stop;
  stop.type = MessageType::kStop;
  b.send(stop);
  b.tick();
  EXPECT_NEAR(b.core.outputs().duty.left, 0.58f, 1e-5f);  // one ramp step down
  b.run_ms(400);
  EXPECT_TRUE(b.all_zero());
  EXPECT_EQ(b.core.mode(), Mode::kStopped);
  EXPECT_EQ(b.core.watchdog_trips(), 0u);  // stopped is not driving: nothing to trip

  for (int i = 0; i < 30; ++i) {
    b.send(sides(6000, 6000));
    b.run_ms(20);
  }
  stop.stop.immediate = true;
  b.send(stop);
  b.tick();
  EXPECT_TRUE(b.all_zero());
}

TEST(MotorController, GarbageNeverMovesAMotorAndIsCounted) {
  Board b;
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> noise(20000);
  for (auto& x : noise) x = static_cast<std::uint8_t>(byte(rng));
  for (std::size_t i = 0; i < noise.size(); i += 100) {
    b.send_bytes(
        {noise.begin() + static_cast<long>(i), noise.begin() + static_cast<long>(i + 100)});
    b.tick();
    ASSERT_TRUE(b.all_zero()) << "after " << i << " bytes";
  }
  EXPECT_EQ(b.core.mode(), Mode::kIdle);
  EXPECT_EQ(b.core.rx_counters().ok, 1u);         // the Board's CONFIG only
  EXPECT_GT(b.core.rx_counters().errors(), 50u);  // about one delimiter per 256 random bytes

  b.send_bytes({0});  // ends the noise's last partial frame
  // A valid drive frame with its CRC corrupted, truncated, or padded past the maximum size.
  auto good = wire(sides(9000, 9000));
  auto bad_crc = good;
  bad_crc[good.size() - 2] ^= 0x01;
  b.send_bytes(bad_crc);
  auto truncated = std::vector<std::uint8_t>(good.begin(), good.begin() + 5);
  truncated.push_back(0);
  b.send_bytes(truncated);
  std::vector<std::uint8_t> oversize(kMaxEncodedSize + 10, 0x42);
  oversize.push_back(0);
  b.send_bytes(oversize);
  const RxCounters before = b.core.rx_counters();
  b.run_ms(200);
  EXPECT_TRUE(b.all_zero());
  EXPECT_EQ(b.core.mode(), Mode::kIdle);

  // The parser resynchronises: the next good frame is taken.
  b.send_bytes(good);
  b.tick();
  EXPECT_EQ(b.core.mode(), Mode::kSides);
  EXPECT_FALSE(b.all_zero());
  EXPECT_EQ(b.core.rx_counters().ok, 2u);
  EXPECT_GE(before.crc, 1u);
  EXPECT_GE(before.framing, 1u);
  EXPECT_GE(before.oversize, 1u);
}

TEST(MotorController, CorruptFrameDoesNotChangeTheCommandInForce) {
  Board b;
  b.send(sides(2000, 2000, 1));
  b.run_ms(200);
  auto faster = wire(sides(9000, -9000, 2));
  faster[3] ^= 0x40;  // inside the payload
  b.send_bytes(faster);
  b.send(sides(2000, 2000, 3));
  b.run_ms(200);
  EXPECT_FLOAT_EQ(b.core.outputs().duty.left, 0.2f);
  EXPECT_FLOAT_EQ(b.core.outputs().duty.right, 0.2f);
  EXPECT_EQ(b.core.status().rx_crc_errors + b.core.status().rx_framing_errors, 1);
}

TEST(MotorController, StatusAtItsRateWithCounters) {
  Board b;
  b.drain_status();
  b.run_ms(1000);
  const auto statuses = b.drain_status();
  EXPECT_EQ(statuses.size(), 20u);  // 50 ms period over 1 s
  ASSERT_FALSE(statuses.empty());
  EXPECT_EQ(statuses.back().battery_mv, 25600);
  EXPECT_EQ(statuses.back().firmware_minor, 2);
  EXPECT_EQ(statuses.back().mode, Mode::kIdle);

  Message cfg;
  cfg.type = MessageType::kConfig;
  cfg.config.status_period_ms = 100;
  b.send(cfg);
  const std::vector<std::uint8_t> junk{0x05, 0x01, 0x00};
  b.send_bytes(junk);
  b.run_ms(1000);
  const auto slower = b.drain_status();
  EXPECT_EQ(slower.size(), 10u);
  ASSERT_FALSE(slower.empty());
  EXPECT_EQ(slower.back().config_generation, 2);  // Board's own and this one
  EXPECT_EQ(slower.back().rx_ok, 2);
  EXPECT_EQ(slower.back().rx_framing_errors, 1);
}

TEST(MotorController, StatusKeepsItsAverageRateWithIrregularTicks) {
  MotorController core;
  FrameParser parser;
  int statuses = 0;
  for (std::uint32_t now = 0; now <= 13000; now += 13) {  // 13 ms ticks, 50 ms period
    BoardInputs in;
    in.now_ms = now;
    core.step(in);
    std::uint8_t buf[256];
    const std::size_t n = core.read_tx(buf, sizeof buf);
    for (std::size_t i = 0; i < n; ++i) {
      Message m;
      if (parser.feed(buf[i], m) == FrameParser::Result::kMessage) ++statuses;
    }
  }
  // 13 s at 20 Hz plus the one at boot; a period restarted at each late tick would give 251.
  EXPECT_NEAR(statuses, 261, 1);
}

TEST(MotorController, StallIsFlaggedWhenEncodersDoNotMove) {
  MotorController core;
  configure(core);
  std::uint32_t now = 0;
  for (int i = 0; i < 100; ++i) {
    Message m = sides(5000, 5000);
    const auto w = wire(m);
    core.receive(w.data(), w.size(), now);
    now += 10;
    BoardInputs in;
    in.now_ms = now;
    in.battery_mv = 21000;                              // low
    in.encoder_left = 0;                                // blocked
    in.encoder_right = static_cast<std::int32_t>(now);  // turning
    core.step(in);
  }
  const Status s = core.status();
  EXPECT_TRUE(s.fault_flags & kFaultStallLeft);
  EXPECT_FALSE(s.fault_flags & kFaultStallRight);
  EXPECT_TRUE(s.fault_flags & kFaultBatteryLow);
}

TEST(MotorController, ClockWrapDoesNotTripTheWatchdog) {
  MotorController core;
  configure(core);
  std::uint32_t now = 0xFFFFFF00u;
  for (int i = 0; i < 60; ++i) {
    const auto w = wire(sides(4000, 4000));
    core.receive(w.data(), w.size(), now);
    now += 10;  // wraps through zero
    BoardInputs in;
    in.now_ms = now;
    in.encoder_left = i;
    in.encoder_right = i;
    core.step(in);
  }
  EXPECT_EQ(core.watchdog_trips(), 0u);
  EXPECT_EQ(core.mode(), Mode::kSides);
}

TEST(MotorController, LimitChangesWhileMovingAreAccepted) {
  Board b;
  b.send(sides(6000, 6000));
  b.run_ms(100);
  Config c;
  c.max_speed_mmps = 200;
  c.session = 4;
  b.send(config_msg(c));
  EXPECT_EQ(b.core.status().config_generation, 2);
  EXPECT_EQ(b.core.status().config_session, 4);
}

TEST(MotorController, EncoderSignsFollowTheConfiguration) {
  Board b;
  b.run_ms(100);
  Status s = b.core.status();
  // Board::tick feeds now_ms to both encoders; the right one is negated by default.
  EXPECT_EQ(s.encoder_left, static_cast<std::int32_t>(b.now_ms));
  EXPECT_EQ(s.encoder_right, -static_cast<std::int32_t>(b.now_ms));
  Config c;
  c.encoder_invert_mask = 0x01;
  b.send(config_msg(c));
  b.tick();
  s = b.core.status();
  EXPECT_EQ(s.encoder_left, -static_cast<std::int32_t>(b.now_ms));
  EXPECT_EQ(s.encoder_right, static_cast<std::int32_t>(b.now_ms));
}

TEST(QuadratureDecoder, StartsFromThePinLevelsAndCountsBothWays) {
  QuadratureDecoder d;
  d.begin(true, true);    // the encoder rests at A = B = 1
  d.update(false, true);  // 11 -> 01: one step forward, not a spurious reverse count
  EXPECT_EQ(d.count(), 1);
  EXPECT_EQ(d.invalid_transitions(), 0u);
  d.update(false, false);
  d.update(true, false);
  d.update(true, true);
  EXPECT_EQ(d.count(), 4);
  for (int i = 0; i < 3; ++i) {  // and back past zero
    d.update(true, false);
    d.update(false, false);
    d.update(false, true);
    d.update(true, true);
  }
  EXPECT_EQ(d.count(), -8);
  d.update(false, false);  // both changed: a missed edge
  EXPECT_EQ(d.invalid_transitions(), 1u);
  EXPECT_EQ(d.count(), -8);
}

TEST(StatusLed, HealthyAndStoppedBlinkDifferently) {
  int healthy = 0;
  int tripped = 0;
  for (std::uint32_t t = 0; t < 1000; t += 10) {
    healthy += status_led_on(t, Mode::kSides) ? 1 : 0;
    tripped += status_led_on(t, Mode::kWatchdog) ? 1 : 0;
  }
  EXPECT_EQ(healthy, 10);  // 100 ms of each second
  EXPECT_EQ(tripped, 50);  // half the time
}

}  // namespace
}  // namespace rb5::motor
