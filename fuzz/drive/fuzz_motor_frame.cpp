// libFuzzer target for the motor frame parser and the firmware core behind it. Checks, beyond
// "no crash, no hang, no UB": every accepted frame re-encodes to a frame that decodes the same,
// the motors never move unless a valid drive frame with a non-zero command was accepted, a
// drive command never outlives the longest lifetime a CONFIG can give (1 s) without a fresh
// drive frame (heartbeats do not count), and a direction (invert mask) never changes while the
// outputs are non-zero.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "core/frame_parser.hpp"
#include "core/motor_controller.hpp"
#include "core/protocol.hpp"

namespace {

using namespace rb5::motor;

void check_round_trip(const Message& m) {
  std::uint8_t wire[kMaxWireSize];
  const std::size_t n = encode_frame(m, wire, sizeof wire);
  if (n == 0 || wire[n - 1] != 0) std::abort();
  Message again;
  if (decode_frame(wire, n - 1, again) != DecodeResult::kOk) std::abort();
  std::uint8_t wire2[kMaxWireSize];
  const std::size_t n2 = encode_frame(again, wire2, sizeof wire2);
  if (n2 != n || std::memcmp(wire, wire2, n) != 0) std::abort();
}

bool moves(const Message& m) {
  if (m.type == MessageType::kDriveSides) return m.sides.left != 0 || m.sides.right != 0;
  if (m.type == MessageType::kDriveVelocity) {
    return m.velocity.linear_mmps != 0 || m.velocity.angular_mradps != 0;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Whole input as one encoded frame.
  Message whole;
  if (decode_frame(data, size, whole) == DecodeResult::kOk) check_round_trip(whole);

  // As a byte stream into the parser and, in chunks, into the board with time running.
  FrameParser parser;
  MotorController core;
  bool drive_accepted = false;
  std::optional<std::uint32_t> drive_frame_at;  // when the last drive frame was accepted
  std::uint8_t invert_mask = core.config().invert_mask;
  bool was_zero = true;
  std::uint32_t now_ms = 0;
  std::size_t i = 0;
  while (i < size) {
    const std::size_t chunk = 1 + data[i] % 16;
    const std::size_t end = i + chunk < size ? i + chunk : size;
    for (std::size_t k = i; k < end; ++k) {
      Message m;
      if (parser.feed(data[k], m) == FrameParser::Result::kMessage) {
        check_round_trip(m);
        if (moves(m)) drive_accepted = true;
        if (m.type == MessageType::kDriveSides || m.type == MessageType::kDriveVelocity) {
          drive_frame_at = now_ms;
        }
      }
    }
    core.receive(data + i, end - i, now_ms);
    now_ms += 10;
    BoardInputs in;
    in.now_ms = now_ms;
    core.step(in);
    const MotorOutputs& out = core.outputs();
    const bool zero = out.duty.left == 0.0f && out.duty.right == 0.0f;
    if (!drive_accepted) {
      if (!zero) std::abort();
      for (const PwmPair& p : out.pwm) {
        if (p.in1 != p.in2) std::abort();  // braking (both high) or coasting (both low) only
      }
    }
    if (drive_frame_at) {
      if (!zero && now_ms - *drive_frame_at > kMaxWatchdogMs + 10u) std::abort();
    }
    if (core.config().invert_mask != invert_mask && !was_zero) std::abort();
    invert_mask = core.config().invert_mask;
    was_zero = zero;
    std::uint8_t tx[256];
    while (core.read_tx(tx, sizeof tx) > 0) {
    }
    Event e;
    while (core.pop_event(e)) {
    }
    i = end;
  }
  // The board's counters agree with an independent parser over the same bytes.
  if (core.rx_counters().ok != parser.counters().ok) std::abort();
  if (core.rx_counters().errors() != parser.counters().errors()) std::abort();
  return 0;
}
