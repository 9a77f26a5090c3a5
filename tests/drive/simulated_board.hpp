// A firmware core on a simulated clock for the drive tests: bytes straight into receive(), its
// STATUS output parsed after every tick as a host would.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/motor_controller.hpp"
#include "core/protocol.hpp"

namespace rb5::motor::testing {

constexpr std::uint32_t kTickMs = 10;
constexpr std::uint16_t kFull = 4096;  // always high at 12 bits

inline std::vector<std::uint8_t> wire(const Message& m) {
  std::vector<std::uint8_t> w(kMaxWireSize);
  w.resize(encode_frame(m, w.data(), w.size()));
  return w;
}

inline Message sides(std::int16_t l, std::int16_t r, std::uint16_t seq = 0) {
  Message m;
  m.type = MessageType::kDriveSides;
  m.seq = seq;
  m.sides = {l, r};
  return m;
}

/// A CONFIG with the boot defaults: a board drives only after one since boot.
inline void configure(MotorController& core) {
  Message m;
  m.type = MessageType::kConfig;
  std::vector<std::uint8_t> w(kMaxWireSize);
  w.resize(encode_frame(m, w.data(), w.size()));
  core.receive(w.data(), w.size(), 0);
}

/// A board on a simulated clock; its STATUS output is parsed after every tick, as a host would.
struct Board {
  MotorController core;
  std::uint32_t now_ms = 0;
  FrameParser tx_parser;
  std::vector<Status> statuses;

  /// Configured with the boot defaults (a board drives only after a CONFIG since boot), or not.
  explicit Board(bool configure = true) {
    if (!configure) return;
    testing::configure(core);
    Event e;
    while (core.pop_event(e)) {
    }
  }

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
  /// Zero duty, and every driver either braking (both inputs high) or coasting (both low).
  bool all_zero() const {
    for (const PwmPair& p : core.outputs().pwm) {
      if (p.in1 != p.in2 || (p.in1 != 0 && p.in1 != kFull)) return false;
    }
    return core.outputs().duty.left == 0.0f && core.outputs().duty.right == 0.0f;
  }
  bool all_pwm(std::uint16_t in1, std::uint16_t in2) const {
    for (const PwmPair& p : core.outputs().pwm) {
      if (p.in1 != in1 || p.in2 != in2) return false;
    }
    return true;
  }
  std::vector<Status> drain_status() {
    EXPECT_EQ(tx_parser.counters().errors(), 0u);
    EXPECT_EQ(core.tx_dropped(), 0u);
    std::vector<Status> out;
    out.swap(statuses);
    return out;
  }
};

inline Message config_msg(const Config& c, std::uint16_t seq = 0) {
  Message m;
  m.type = MessageType::kConfig;
  m.seq = seq;
  m.config = c;
  return m;
}

}  // namespace rb5::motor::testing
