// Where the runtime's wheel command goes. The runtime calls command() (or stop()) once per
// control tick and service() every loop iteration; an output must stop the motors by itself if
// command() is not called again in time (MotorLink: command_lifetime, then the board's own
// 300 ms watchdog), so a hung loop never leaves the motors running.
#pragma once
#include <chrono>
#include <limits>

#include "common/wheel_command.hpp"
#include "drive/motor_link.hpp"

namespace rb5::robot {

class MotorOutput {
 public:
  virtual ~MotorOutput() = default;
  /// The command for this control tick (finite; zero means stand still).
  virtual void command(const WheelCommand& command) = 0;
  /// Stop now (shutdown, e-stop, fault).
  virtual void stop() = 0;
  /// Moves bytes: sends what is due, reads STATUS; waits at most `max_wait`.
  virtual void service(std::chrono::milliseconds max_wait) = 0;
  virtual bool link_up() const = 0;
  /// The board's battery voltage [V], NaN when unknown.
  virtual double battery_v() const = 0;
};

/// The MotorLink (src/drive) over a serial port as the runtime's output.
class MotorLinkOutput : public MotorOutput {
 public:
  explicit MotorLinkOutput(MotorLink& link) : link_(link) {}
  void command(const WheelCommand& command) override { link_.set_command(command); }
  void stop() override { link_.stop(/*immediate=*/true); }
  void service(std::chrono::milliseconds max_wait) override { link_.update(max_wait); }
  bool link_up() const override { return link_.link_up(); }
  double battery_v() const override {
    const auto& status = link_.latest_status();
    return status ? status->battery_mv / 1000.0 : std::numeric_limits<double>::quiet_NaN();
  }
  MotorLink& link() { return link_; }

 private:
  MotorLink& link_;
};

}  // namespace rb5::robot
