// Framing, CRC and message layout of the motor protocol (firmware core, built for the host).
#include "core/protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/cobs.hpp"
#include "core/crc16.hpp"

namespace rb5::motor {
namespace {

std::vector<std::uint8_t> encode(const Message& m) {
  std::vector<std::uint8_t> wire(kMaxWireSize);
  wire.resize(encode_frame(m, wire.data(), wire.size()));
  return wire;
}

/// Decodes a wire frame (with its trailing delimiter).
DecodeResult decode(const std::vector<std::uint8_t>& wire, Message& out) {
  return decode_frame(wire.data(), wire.size() - 1, out);
}

TEST(Crc16, CcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(crc16_ccitt(reinterpret_cast<const std::uint8_t*>(check), std::strlen(check)), 0x29B1);
  EXPECT_EQ(crc16_ccitt(nullptr, 0), 0xFFFF);
}

TEST(Cobs, KnownVectors) {
  struct Case {
    std::vector<std::uint8_t> raw, encoded;
  };
  // Examples from Cheshire & Baker / the Wikipedia COBS article.
  const std::vector<Case> cases = {
      {{0x00}, {0x01, 0x01}},
      {{0x00, 0x00}, {0x01, 0x01, 0x01}},
      {{0x00, 0x11, 0x00}, {0x01, 0x02, 0x11, 0x01}},
      {{0x11, 0x22, 0x00, 0x33}, {0x03, 0x11, 0x22, 0x02, 0x33}},
      {{0x11, 0x22, 0x33, 0x44}, {0x05, 0x11, 0x22, 0x33, 0x44}},
      {{0x11, 0x00, 0x00, 0x00}, {0x02, 0x11, 0x01, 0x01, 0x01}},
  };
  for (const auto& c : cases) {
    std::array<std::uint8_t, 16> buf{};
    const std::size_t n = cobs_encode(c.raw.data(), c.raw.size(), buf.data(), buf.size());
    EXPECT_EQ(std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n)),
              c.encoded);
    std::array<std::uint8_t, 16> back{};
    const int m = cobs_decode(c.encoded.data(), c.encoded.size(), back.data(), back.size());
    ASSERT_EQ(m, static_cast<int>(c.raw.size()));
    EXPECT_EQ(std::vector<std::uint8_t>(back.begin(), back.begin() + m), c.raw);
  }
}

TEST(Cobs, LongRunsWithoutZeros) {
  std::vector<std::uint8_t> raw(300);
  for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<std::uint8_t>(i % 255 + 1);
  std::vector<std::uint8_t> enc(cobs_max_encoded_size(raw.size()));
  const std::size_t n = cobs_encode(raw.data(), raw.size(), enc.data(), enc.size());
  ASSERT_GT(n, raw.size());
  for (std::size_t i = 0; i < n; ++i) EXPECT_NE(enc[i], 0) << i;
  std::vector<std::uint8_t> back(raw.size());
  EXPECT_EQ(cobs_decode(enc.data(), n, back.data(), back.size()), static_cast<int>(raw.size()));
  EXPECT_EQ(back, raw);
  EXPECT_EQ(cobs_encode(raw.data(), raw.size(), enc.data(), n - 1), 0u);  // too small
}

TEST(Cobs, RejectsInvalidInput) {
  std::array<std::uint8_t, 8> out{};
  const std::array<std::uint8_t, 3> past_end{0x05, 0x11, 0x22};
  EXPECT_EQ(cobs_decode(past_end.data(), past_end.size(), out.data(), out.size()), -1);
  const std::array<std::uint8_t, 3> zero_inside{0x03, 0x00, 0x22};
  EXPECT_EQ(cobs_decode(zero_inside.data(), zero_inside.size(), out.data(), out.size()), -1);
}

TEST(Protocol, DriveVelocityBytesAreAsDocumented) {
  // docs/motor-protocol.md, "Worked example": v = 0.25 m/s, omega = -0.5 rad/s, seq 7.
  Message m;
  m.type = MessageType::kDriveVelocity;
  m.seq = 7;
  m.velocity = {250, -500};
  // Computed independently (Python, CRC-16/CCITT-FALSE = 0x72E2, then COBS), protocol v2.
  const std::vector<std::uint8_t> expected{0x04, 0x02, 0x01, 0x07, 0x02, 0xFA,
                                           0x05, 0x0C, 0xFE, 0xE2, 0x72, 0x00};
  EXPECT_EQ(encode(m), expected);
}

TEST(Protocol, EveryMessageRoundTrips) {
  std::vector<Message> messages;
  Message m;
  m.seq = 0xBEEF;
  m.type = MessageType::kDriveVelocity;
  m.velocity = {-32768, 32767};
  messages.push_back(m);
  m.type = MessageType::kDriveSides;
  m.sides = {-10000, 10000};
  messages.push_back(m);
  m.type = MessageType::kStop;
  m.stop.immediate = true;
  messages.push_back(m);
  m.type = MessageType::kHeartbeat;
  m.heartbeat.command_seq = 0x1234;
  messages.push_back(m);
  m.type = MessageType::kConfig;
  m.config.max_speed_mmps = 400;
  m.config.watchdog_ms = 250;
  m.config.watchdog_ramp_ms = 50;
  m.config.invert_mask = 0x2A;
  m.config.encoder_invert_mask = 0x01;
  m.config.session = 0xCAFE;
  messages.push_back(m);
  m.type = MessageType::kStatus;
  m.status.uptime_ms = 0xFFFFFFF0u;
  m.status.encoder_left = -123456789;
  m.status.encoder_right = 987654321;
  m.status.battery_mv = 25600;
  m.status.fault_flags = kFaultStallLeft | kFaultBatteryLow;
  m.status.mode = Mode::kWatchdog;
  m.status.target_left = -10000;
  m.status.output_right = 4321;
  m.status.rx_crc_errors = 65535;
  m.status.config_generation = 9;
  m.status.firmware_minor = 2;
  m.status.config_session = 0xCAFE;
  m.status.configs_rejected = 3;
  m.status.config_reject = ConfigReject::kDirectionWhileMoving;
  messages.push_back(m);

  for (const Message& in : messages) {
    const std::vector<std::uint8_t> wire = encode(in);
    ASSERT_GT(wire.size(), 0u);
    ASSERT_LE(wire.size(), kMaxWireSize);
    EXPECT_EQ(wire.back(), 0);
    for (std::size_t i = 0; i + 1 < wire.size(); ++i) ASSERT_NE(wire[i], 0);
    Message out;
    ASSERT_EQ(decode(wire, out), DecodeResult::kOk) << to_string(in.type);
    EXPECT_EQ(out.type, in.type);
    EXPECT_EQ(out.seq, in.seq);
    switch (in.type) {
      case MessageType::kDriveVelocity:
        EXPECT_EQ(out.velocity.linear_mmps, in.velocity.linear_mmps);
        EXPECT_EQ(out.velocity.angular_mradps, in.velocity.angular_mradps);
        break;
      case MessageType::kDriveSides:
        EXPECT_EQ(out.sides.left, in.sides.left);
        EXPECT_EQ(out.sides.right, in.sides.right);
        break;
      case MessageType::kStop:
        EXPECT_EQ(out.stop.immediate, in.stop.immediate);
        break;
      case MessageType::kHeartbeat:
        EXPECT_EQ(out.heartbeat.command_seq, in.heartbeat.command_seq);
        break;
      case MessageType::kConfig:
        EXPECT_EQ(out.config.max_speed_mmps, 400);
        EXPECT_EQ(out.config.watchdog_ms, 250);
        EXPECT_EQ(out.config.watchdog_ramp_ms, 50);
        EXPECT_EQ(out.config.invert_mask, 0x2A);
        EXPECT_EQ(out.config.status_period_ms, in.config.status_period_ms);
        EXPECT_EQ(out.config.encoder_invert_mask, 0x01);
        EXPECT_EQ(out.config.session, 0xCAFE);
        break;
      case MessageType::kStatus:
        EXPECT_EQ(out.status.uptime_ms, in.status.uptime_ms);
        EXPECT_EQ(out.status.encoder_left, in.status.encoder_left);
        EXPECT_EQ(out.status.encoder_right, in.status.encoder_right);
        EXPECT_EQ(out.status.battery_mv, 25600);
        EXPECT_EQ(out.status.fault_flags, in.status.fault_flags);
        EXPECT_EQ(out.status.mode, Mode::kWatchdog);
        EXPECT_EQ(out.status.target_left, -10000);
        EXPECT_EQ(out.status.output_right, 4321);
        EXPECT_EQ(out.status.rx_crc_errors, 65535);
        EXPECT_EQ(out.status.config_generation, 9);
        EXPECT_EQ(out.status.firmware_minor, 2);
        EXPECT_EQ(out.status.config_session, 0xCAFE);
        EXPECT_EQ(out.status.configs_rejected, 3);
        EXPECT_EQ(out.status.config_reject, ConfigReject::kDirectionWhileMoving);
        break;
    }
  }
}

/// Builds a raw (pre-COBS) frame with a correct CRC, then COBS-encodes it.
std::vector<std::uint8_t> raw_frame(std::vector<std::uint8_t> body) {
  const std::uint16_t crc = crc16_ccitt(body.data(), body.size());
  body.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  body.push_back(static_cast<std::uint8_t>(crc >> 8));
  std::vector<std::uint8_t> enc(cobs_max_encoded_size(body.size()) + 1);
  enc.resize(cobs_encode(body.data(), body.size(), enc.data(), enc.size()));
  enc.push_back(0);
  return enc;
}

TEST(Protocol, EachRejectionHasItsCause) {
  Message out;
  out.seq = 42;
  // Good CRC, wrong content.
  // Version 1 (heartbeats that extend commands) is refused, not misread.
  EXPECT_EQ(decode(raw_frame({1, 0x04, 0, 0, 0, 0}), out), DecodeResult::kVersion);
  EXPECT_EQ(decode(raw_frame({2, 0x7F, 0, 0}), out), DecodeResult::kUnknownType);
  EXPECT_EQ(decode(raw_frame({2, 0x01, 0, 0, 1, 2}), out), DecodeResult::kLength);
  // Sides beyond full duty (10001), stop flags with unknown bits, config with a 10 ms watchdog.
  EXPECT_EQ(decode(raw_frame({2, 0x02, 0, 0, 0x11, 0x27, 0, 0}), out), DecodeResult::kValue);
  EXPECT_EQ(decode(raw_frame({2, 0x03, 0, 0, 0x02}), out), DecodeResult::kValue);
  Message cfg;
  cfg.type = MessageType::kConfig;
  cfg.config.watchdog_ms = 10;
  std::vector<std::uint8_t> wire(kMaxWireSize);
  wire.resize(encode_frame(cfg, wire.data(), wire.size()));
  EXPECT_EQ(decode(wire, out), DecodeResult::kValue);
  // Too short (header only, no CRC), bad COBS, oversize.
  const std::vector<std::uint8_t> short_frame{0x03, 0x01, 0x04, 0x00};
  EXPECT_EQ(decode(short_frame, out), DecodeResult::kTooShort);
  const std::vector<std::uint8_t> bad_cobs{0x09, 0x01, 0x02, 0x00};
  EXPECT_EQ(decode(bad_cobs, out), DecodeResult::kFraming);
  const std::vector<std::uint8_t> huge(kMaxEncodedSize + 2, 0x01);
  EXPECT_EQ(decode(huge, out), DecodeResult::kOversize);
  EXPECT_EQ(out.seq, 42);  // untouched by every failure
}

TEST(Protocol, EverySingleBitFlipIsRejected) {
  Message m;
  m.type = MessageType::kDriveSides;
  m.seq = 3;
  m.sides = {5000, -2500};
  const std::vector<std::uint8_t> wire = encode(m);
  int accepted = 0;
  for (std::size_t i = 0; i + 1 < wire.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> bad = wire;
      bad[i] = static_cast<std::uint8_t>(bad[i] ^ (1u << bit));
      Message out;
      if (bad[i] == 0) continue;  // becomes a delimiter: a truncated frame, tested elsewhere
      if (decode(bad, out) == DecodeResult::kOk) ++accepted;
    }
  }
  EXPECT_EQ(accepted, 0);
}

TEST(Protocol, ConfigValidation) {
  Config c;
  EXPECT_TRUE(is_valid(c));
  c.watchdog_ramp_ms = 400;  // longer than the watchdog
  EXPECT_FALSE(is_valid(c));
  c = Config{};
  c.status_period_ms = 5;
  EXPECT_FALSE(is_valid(c));
  c = Config{};
  c.invert_mask = 0x40;  // a seventh driver
  EXPECT_FALSE(is_valid(c));
  c = Config{};
  c.ramp_milli_per_s = 0;
  EXPECT_FALSE(is_valid(c));
  // A drive command lives at most 1 s (issue 9: a CONFIG raised it to 5 s before).
  c = Config{};
  c.watchdog_ms = 1000;
  EXPECT_TRUE(is_valid(c));
  c.watchdog_ms = 1001;
  EXPECT_FALSE(is_valid(c));
  c = Config{};
  c.encoder_invert_mask = 0x04;  // a third encoder
  EXPECT_FALSE(is_valid(c));
}

TEST(Protocol, BootDefaultsMatchTheWiringConvention) {
  // pins.h: all six motors and both encoders wired alike; the right set is mounted mirrored.
  const Config c;
  EXPECT_EQ(c.invert_mask, 0x38);
  EXPECT_EQ(c.encoder_invert_mask, 0x02);
  EXPECT_EQ(c.session, 0);
}

TEST(Protocol, StatusFaultBitsOfTheMissingDriverFaultPinAreRefused) {
  // Bits 4..7 are unused (the DRV8871 has no fault output): a STATUS claiming them is invalid.
  Message m;
  m.type = MessageType::kStatus;
  m.status.fault_flags = 1u << 4;
  Message out;
  EXPECT_EQ(decode(encode(m), out), DecodeResult::kValue);
  m.status.fault_flags = kFaultStallRight;
  EXPECT_EQ(decode(encode(m), out), DecodeResult::kOk);
}

TEST(Protocol, EncodeRefusesSmallBuffer) {
  Message m;
  m.type = MessageType::kStatus;
  std::array<std::uint8_t, 10> small{};
  EXPECT_EQ(encode_frame(m, small.data(), small.size()), 0u);
}

TEST(Protocol, FuzzSeedsAreCurrentFrames) {
  // fuzz/seeds/motor_frame: one frame each, written for this protocol version.
  for (const char* name :
       {"config", "drive_sides", "drive_velocity", "heartbeat", "status", "stop"}) {
    const std::string path = std::string(RB5_SOURCE_DIR) + "/fuzz/seeds/motor_frame/" + name;
    std::ifstream in(path, std::ios::binary);
    ASSERT_TRUE(in) << path;
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    ASSERT_GE(bytes.size(), 2u) << path;
    Message out;
    EXPECT_EQ(decode(bytes, out), DecodeResult::kOk) << path;
  }
}

}  // namespace
}  // namespace rb5::motor
