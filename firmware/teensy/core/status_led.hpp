// The board's LED: a heartbeat blink while the control loop runs, so that a hung or dead board
// (LED steady on or off) looks different from a healthy one.
#pragma once

#include <cstdint>

#include "protocol.hpp"

namespace rb5::motor {

/// LED level at `now_ms`: a 100 ms flash each second while healthy, a 5 Hz blink while a drive
/// command has expired (mode watchdog: the host has fallen silent).
inline bool status_led_on(std::uint32_t now_ms, Mode mode) {
  if (mode == Mode::kWatchdog) return now_ms % 200u < 100u;
  return now_ms % 1000u < 100u;
}

}  // namespace rb5::motor
