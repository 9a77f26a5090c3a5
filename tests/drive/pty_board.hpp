// The firmware core (the Teensy's) behind a pseudo-terminal, stepped by the test at a time it
// chooses: with a ManualClock for the host link, a whole MotorLink exchange runs in simulated
// time, exact whatever the machine's load.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

#include "core/motor_controller.hpp"
#include "serial/pseudo_terminal.hpp"

namespace rb5::testing {

/// The firmware core behind a pty, one step per call at `now_ms`.
struct PtyBoard {
  PseudoTerminal pty;
  motor::MotorController core;
  std::array<std::uint8_t, 512> buffer{};

  void step(std::uint32_t now_ms) {
    const std::size_t n = pty.read_master(buffer, std::chrono::milliseconds(0));
    if (n > 0) core.receive(buffer.data(), n, now_ms);
    motor::BoardInputs in;
    in.now_ms = now_ms;
    in.battery_mv = 25600;
    core.step(in);
    std::size_t tx = 0;
    while ((tx = core.read_tx(buffer.data(), buffer.size())) > 0)
      pty.write_master({buffer.data(), tx});
  }
};

}  // namespace rb5::testing
