// The firmware core in simulated time: commands, ramp, mixing, watchdog, rejection of garbage,
// STATUS rate. No serial device: bytes go straight into receive().
#include "core/motor_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/protocol.hpp"

namespace rb5::motor {
namespace {

constexpr std::uint32_t kTickMs = 10;

std::vector<std::uint8_t> wire(const Message& m) {
  std::vector<std::uint8_t> w(kMaxWireSize);
  w.resize(encode_frame(m, w.data(), w.size()));
  return w;
}

Message sides(std::int16_t l, std::int16_t r, std::uint16_t seq = 0) {
  Message m;
  m.type = MessageType::kDriveSides;
  m.seq = seq;
  m.sides = {l, r};
  return m;
}

/// A board on a simulated clock; its STATUS output is parsed after every tick, as a host would.
struct Board {
  MotorController core;
  std::uint32_t now_ms = 0;
  FrameParser tx_parser;
  std::vector<Status> statuses;

  void send(const Message& m) {
    const auto w = wire(m);
    core.receive(w.data(), w.size(), now_ms);
  }
  void send_bytes(const std::vector<std::uint8_t>& bytes) {
    core.receive(bytes.data(), bytes.size(), now_ms);
  }
  void tick() {
    now_ms += kTickMs;
    BoardInputs in;
    in.now_ms = now_ms;
    in.battery_mv = 25600;
    in.encoder_left = static_cast<std::int32_t>(now_ms);  // "moving": no stall
    in.encoder_right = static_cast<std::int32_t>(now_ms);
    core.step(in);
    std::uint8_t buf[512];
    std::size_t n = 0;
    while ((n = core.read_tx(buf, sizeof buf)) > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        Message m;
        if (tx_parser.feed(buf[i], m) == FrameParser::Result::kMessage)
          statuses.push_back(m.status);
      }
    }
  }
  void run_ms(std::uint32_t ms) {
    for (std::uint32_t t = 0; t < ms; t += kTickMs) tick();
  }
  bool all_zero() const {
    for (const PwmPair& p : core.outputs().pwm) {
      if (p.in1 != 0 || p.in2 != 0) return false;
    }
    return core.outputs().duty.left == 0.0f && core.outputs().duty.right == 0.0f;
  }
  std::vector<Status> drain_status() {
    EXPECT_EQ(tx_parser.counters().errors(), 0u);
    EXPECT_EQ(core.tx_dropped(), 0u);
    std::vector<Status> out;
    out.swap(statuses);
    return out;
  }
};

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
    EXPECT_EQ(pwm[static_cast<std::size_t>(i)].in1, 2048) << i;  // left forward: IN1 PWM
    EXPECT_EQ(pwm[static_cast<std::size_t>(i)].in2, 0) << i;
    EXPECT_EQ(pwm[static_cast<std::size_t>(i + 3)].in1, 0) << i;  // right reverse: IN2 PWM
    EXPECT_EQ(pwm[static_cast<std::size_t>(i + 3)].in2, 2048) << i;
  }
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
  const DriverPwm pwm = to_driver_pwm({0.25f, 0.25f}, 0b000100, 4000);
  EXPECT_EQ(pwm[1].in1, 1000);
  EXPECT_EQ(pwm[2].in1, 0);
  EXPECT_EQ(pwm[2].in2, 1000);
}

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

TEST(MotorController, MatchingHeartbeatsKeepTheCommandStaleOnesDoNot) {
  Board b;
  b.send(sides(3000, 3000, 5));
  for (int i = 0; i < 50; ++i) {  // 1 s of heartbeats naming command 5
    Message hb;
    hb.type = MessageType::kHeartbeat;
    hb.heartbeat.command_seq = 5;
    b.send(hb);
    b.run_ms(20);
  }
  EXPECT_EQ(b.core.mode(), Mode::kSides);
  EXPECT_FLOAT_EQ(b.core.outputs().duty.left, 0.3f);
  for (int i = 0; i < 30; ++i) {  // the host believes command 6 is in force: not fed
    Message hb;
    hb.type = MessageType::kHeartbeat;
    hb.heartbeat.command_seq = 6;
    b.send(hb);
    b.run_ms(20);
  }
  EXPECT_EQ(b.core.mode(), Mode::kWatchdog);
  EXPECT_TRUE(b.all_zero());
  EXPECT_EQ(b.core.stale_heartbeats(), 30u);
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
  EXPECT_EQ(b.core.rx_counters().ok, 0u);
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
  EXPECT_EQ(b.core.rx_counters().ok, 1u);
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
  EXPECT_EQ(statuses.back().firmware_minor, 1);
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
  EXPECT_EQ(slower.back().config_generation, 1);
  EXPECT_EQ(slower.back().rx_ok, 1);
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

}  // namespace
}  // namespace rb5::motor
