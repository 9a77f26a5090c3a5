// The motor controller for `rb5 robot --sim`: the Teensy firmware core (firmware/teensy/core, as
// rb5-motor-emulator runs it) behind a pseudo-terminal, stepped by the simulation at its 10 ms
// tick on the simulation's clock. The simulated body moves by what the board drives (its wheel
// duties after ramp and watchdog), never by the host's command directly. The pty can be
// unplugged (closed: the host sees the device go away) and plugged back under the same name.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "common/wheel_command.hpp"
#include "core/motor_controller.hpp"
#include "serial/pseudo_terminal.hpp"

namespace rb5::robot {

class EmulatedTeensy {
 public:
  /// Creates the pty and publishes `link_path` (a symlink the host opens by name).
  explicit EmulatedTeensy(std::string link_path);

  /// Bytes from the host in, one control step of the core at `now_ms`, STATUS bytes out.
  /// `frames_due`: the board's frame count (frames_heard()) the host's writes so far add up to;
  /// the step waits (wall time, at most `wall_limit`) until they have crossed the pty, which
  /// delivers asynchronously: so a frame written before the step is in it on any machine. False
  /// if the wait hit its limit (then the caller resynchronises to frames_heard()).
  bool step(std::uint32_t now_ms, std::uint64_t frames_due = 0,
            std::chrono::milliseconds wall_limit = std::chrono::milliseconds(200));
  /// Frames the board's parser took from the host (valid or not) since boot.
  std::uint64_t frames_heard() const {
    return core_.rx_counters().ok + core_.rx_counters().errors();
  }
  /// Frames the board wrote to the host (COBS delimiters) since boot.
  std::uint64_t frames_written() const { return frames_written_; }
  /// The body velocity the wheels drive now: the board's side duties after ramp and watchdog,
  /// at the board's full-duty ground speed and track width.
  WheelCommand wheel_motion() const;
  /// The wheels are driven (a duty on either side; a zero velocity command in force is not).
  bool moving() const {
    return core_.outputs().duty.left != 0.0f || core_.outputs().duty.right != 0.0f;
  }

  /// Closes the pty (USB unplugged): the host's reads fail, the core keeps running (its
  /// watchdog stops the motors).
  void unplug();
  /// A new pty under the same link path (plugged back in).
  void plug();
  bool plugged() const { return pty_ != nullptr; }

  const motor::MotorController& core() const { return core_; }
  const std::string& link_path() const { return link_path_; }
  std::uint32_t watchdog_trips() const { return core_.watchdog_trips(); }
  /// When the outputs last went from driving to zero (board ms), and how long after the last
  /// valid frame that was: the watchdog's witness.
  std::uint32_t last_stop_ms() const { return last_stop_ms_; }
  std::uint32_t last_stop_since_valid_ms() const { return last_stop_since_valid_ms_; }

 private:
  std::string link_path_;
  std::unique_ptr<PseudoTerminal> pty_;
  motor::MotorController core_;
  std::array<std::uint8_t, 512> buffer_{};
  double encoder_left_m_ = 0.0;
  double encoder_right_m_ = 0.0;
  std::uint32_t last_ms_ = 0;
  bool was_moving_ = false;
  std::uint64_t frames_written_ = 0;
  std::uint32_t last_stop_ms_ = 0;
  std::uint32_t last_stop_since_valid_ms_ = 0;
};

}  // namespace rb5::robot
