// Quadrature encoder counting, small enough for an interrupt handler: call update() with the
// A/B levels on every edge of either channel. An invalid transition (both channels changed:
// a missed edge) is counted and contributes nothing.
#pragma once

#include <cstdint>

namespace rb5::motor {

class QuadratureDecoder {
 public:
  /// `a`, `b`: current channel levels.
  void update(bool a, bool b) {
    const std::uint8_t state = static_cast<std::uint8_t>((a ? 2u : 0u) | (b ? 1u : 0u));
    // Index: previous state << 2 | new state. +1 forward (A leads B), -1 reverse, 0 none/bad.
    static constexpr std::int8_t kStep[16] = {0, -1, 1, 0, 1, 0, 0, -1, -1, 0, 0, 1, 0, 1, -1, 0};
    const std::uint8_t index = static_cast<std::uint8_t>((state_ << 2) | state);
    const std::int8_t step = kStep[index];
    if (step == 0 && state != state_) ++invalid_;
    count_ += step;
    state_ = state;
  }
  std::int32_t count() const { return count_; }
  std::uint32_t invalid_transitions() const { return invalid_; }

 private:
  std::uint8_t state_ = 0;
  std::int32_t count_ = 0;
  std::uint32_t invalid_ = 0;
};

}  // namespace rb5::motor
