// The Jetson's side of the motor-controller link: turns commands into frames over a serial
// device, keeps the board's watchdog fed, parses STATUS, counts errors, and re-opens the device
// when it disappears and comes back (USB unplugged, board reset). Single-threaded: call
// update() from the control loop.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "common/wheel_command.hpp"
#include "core/frame_parser.hpp"
#include "core/protocol.hpp"
#include "serial/serial_port.hpp"

namespace rb5 {

struct MotorLinkOptions {
  /// Device and baud (Teensy USB: any baud; Jetson UART: 115200). A 12-byte command that cannot
  /// be written in 200 ms means the board is not reading: treated as lost, then re-opened.
  SerialOptions serial{
      .device = {}, .baud = 115200, .write_timeout = std::chrono::milliseconds(200)};
  /// The command in force is re-sent at this period: a lost frame is repaired by the next one,
  /// and the board's 300 ms watchdog sees several frames per period.
  std::chrono::milliseconds command_period{50};
  /// Before any command: HEARTBEAT at this period (keeps the link visibly alive).
  std::chrono::milliseconds heartbeat_period{100};
  std::chrono::milliseconds reconnect_period{250};  ///< re-open attempts while the device is gone
  std::chrono::milliseconds status_timeout{300};    ///< no STATUS for this long: link_up() false
  std::optional<motor::Config> config;              ///< sent after every (re)connect when set
};

struct MotorLinkStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t status_received = 0;
  std::uint64_t status_lost = 0;  ///< gaps in the STATUS sequence numbers
  std::uint64_t opens = 0;        ///< successful opens (the first one included)
  std::uint64_t disconnects = 0;  ///< the device went away (read/write failed)
  motor::RxCounters rx;           ///< frames from the board rejected, by cause
  std::uint64_t unexpected = 0;   ///< valid frames of a host-to-board type
  std::string last_error;
};

class MotorLink {
 public:
  using Clock = std::chrono::steady_clock;
  explicit MotorLink(MotorLinkOptions options);

  /// Body velocity (the explorer's output). Non-finite values mean stop.
  void set_command(const WheelCommand& command);
  /// Per-side duty, -1..1. Non-finite values mean stop.
  void set_sides(double left, double right);
  /// STOP: ramp down (immediate = false) or zero the outputs at the next tick.
  void stop(bool immediate = false);
  /// Sends CONFIG now (if connected) and after every reconnect.
  void set_config(const motor::Config& config);

  /// One cycle: re-open if due, send what is due, read and parse for `max_wait` (sending on
  /// schedule meanwhile). Never throws on a device problem: that is counted and retried.
  void update(std::chrono::milliseconds max_wait);

  bool connected() const { return port_.is_open(); }
  /// A STATUS arrived within status_timeout.
  bool link_up() const;
  const std::optional<motor::Status>& latest_status() const { return latest_status_; }
  const MotorLinkStats& stats() const { return stats_; }
  /// Called for each STATUS (from update()).
  void on_status(std::function<void(const motor::Status&)> callback) {
    status_callback_ = std::move(callback);
  }

 private:
  enum class Intent { kNone, kVelocity, kSides, kStop };
  void try_open(Clock::time_point now);
  void send_due(Clock::time_point now);
  void send(motor::Message message);
  void receive(std::span<const std::uint8_t> bytes, Clock::time_point now);
  void lost(const SerialError& e, Clock::time_point now);

  MotorLinkOptions options_;
  SerialPort port_;
  motor::FrameParser parser_;
  MotorLinkStats stats_;

  Intent intent_ = Intent::kNone;
  motor::DriveVelocity velocity_;
  motor::DriveSides sides_;
  bool stop_immediate_ = false;
  bool intent_dirty_ = false;
  bool config_dirty_ = false;
  std::uint16_t next_seq_ = 0;
  std::uint16_t last_command_seq_ = 0;

  Clock::time_point next_open_{};
  Clock::time_point last_send_{};
  Clock::time_point last_status_time_{};
  std::optional<motor::Status> latest_status_;
  std::optional<std::uint16_t> last_status_seq_;
  std::function<void(const motor::Status&)> status_callback_;
};

}  // namespace rb5
