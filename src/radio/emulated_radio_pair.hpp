// Two RN2903 modules (the emulator pair on a SimulatedChannel, behind pseudo-terminals) with a
// real Rn2903Driver on a RadioWorker at each end, on a simulation's ManualClock: what
// `rb5 robot --sim` and the radio link tests put between the robot and the base station. The
// owner moves the clock with advance_to(); the serial exchanges with a module take no simulated
// time (the drivers, workers and the emulator host hold the clock meanwhile, Clock::hold), the
// frames take their time on air.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <memory>

#include "common/clock.hpp"
#include "radio/radio_worker.hpp"
#include "radio/rn2903_driver.hpp"
#include "radio/rn2903_emulator_host.hpp"
#include "serial/serial_port.hpp"

namespace rb5::radio {

struct EmulatedRadioPairConfig {
  ChannelConfig channel;        ///< loss, seed, path loss
  Rn2903EmulatorConfig module;  ///< both modules
  Rn2903DriverConfig driver;    ///< both drivers; their timeouts are in simulated time
  std::size_t max_queue = 16;   ///< each worker's queues, each way [1 ..]
  /// The longest wall time one wait for the radio threads lasts: a guard, so that a module that
  /// never answers still sees its reply timeout come (the clock then moves while held).
  /// [1 .. 10000] ms
  std::chrono::milliseconds hold_limit{1000};
};

class EmulatedRadioPair {
 public:
  static constexpr int kRobot = 0;
  static constexpr int kBase = 1;
  /// Starts the modules, both drivers (the clock moves while they reboot) and both workers.
  /// `clock` must outlive this. Throws std::invalid_argument on a bad setting, Rn2903Error when a
  /// module does not come up.
  EmulatedRadioPair(ManualClock& clock, EmulatedRadioPairConfig config);
  ~EmulatedRadioPair();
  EmulatedRadioPair(const EmulatedRadioPair&) = delete;
  EmulatedRadioPair& operator=(const EmulatedRadioPair&) = delete;

  RadioWorker& robot() { return *workers_[kRobot]; }
  RadioWorker& base() { return *workers_[kBase]; }
  RadioWorker& worker(int node) { return *workers_.at(static_cast<std::size_t>(node)); }
  Rn2903Driver& driver(int node) { return *drivers_.at(static_cast<std::size_t>(node)); }
  Rn2903EmulatorHost& host() { return host_; }

  /// Moves the clock to `t` (never back) once the radio threads let it go, lets the modules act
  /// at `t` (frames end, transmissions report) and waits until the drivers and workers took what
  /// the modules said: afterwards every frame that arrived by `t` is in a worker's queue, so
  /// whatever reads the workers at `t` sees the same frames on any machine. False if a wait hit
  /// hold_limit (then it may not).
  bool advance_to(Clock::time_point t);
  /// Ends the workers (moving the clock meanwhile: a frame on air ends in simulated time), then
  /// the modules. Idempotent.
  void stop();

 private:
  ManualClock& clock_;
  EmulatedRadioPairConfig config_;
  Rn2903EmulatorHost host_;
  std::array<SerialPort, 2> ports_;
  std::array<std::unique_ptr<Rn2903Driver>, 2> drivers_;
  std::array<std::unique_ptr<RadioWorker>, 2> workers_;
  bool stopped_ = false;
};

}  // namespace rb5::radio
