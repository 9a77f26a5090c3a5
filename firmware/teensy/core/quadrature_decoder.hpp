// Quadrature encoder counting, small enough for an interrupt handler: call begin() with the A/B
// levels once before enabling the interrupts, then update() on every edge of either channel. An
// invalid transition (both channels changed: a missed edge) is counted and contributes nothing.
#pragma once

#include <cstdint>

namespace rb5::motor {

class QuadratureDecoder {
 public:
  /// The levels at start: without them the first edge would be judged against state 00 and
  /// could give a spurious count.
  void begin(bool a, bool b) { state_ = encode(a, b); }

  /// `a`, `b`: current channel levels.
  void update(bool a, bool b) {
    const std::uint8_t state = encode(a, b);
    // Index: previous state << 2 | new state. +1 forward (A leads B), -1 reverse, 0 none/bad.
    static constexpr std::int8_t kStep[16] = {0, -1, 1, 0, 1, 0, 0, -1, -1, 0, 0, 1, 0, 1, -1, 0};
    const std::uint8_t index = static_cast<std::uint8_t>((state_ << 2) | state);
    const std::int8_t step = kStep[index];
    if (step == 0 && state != state_) ++invalid_;
    // Unsigned arithmetic wraps modulo 2^32 by definition (a signed overflow would be UB).
    count_ += static_cast<std::uint32_t>(static_cast<std::int32_t>(step));
    state_ = state;
  }
  /// Counts modulo 2^32, read as two's complement (the STATUS encoder fields).
  std::int32_t count() const { return static_cast<std::int32_t>(count_); }
  std::uint32_t invalid_transitions() const { return invalid_; }

 private:
  static std::uint8_t encode(bool a, bool b) {
    return static_cast<std::uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u));
  }

  std::uint8_t state_ = 0;
  std::uint32_t count_ = 0;
  std::uint32_t invalid_ = 0;
};

}  // namespace rb5::motor
