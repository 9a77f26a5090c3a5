// The Jetson's side of the motor-controller link: turns commands into frames over a serial
// device, re-sends the command in force while the caller keeps it fresh, parses STATUS, counts
// errors, re-opens the device when it disappears and comes back (USB unplugged), and notices a
// board that reset behind an open port (UART) by the session its STATUS echoes. Single-threaded:
// call update() from the control loop.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "common/clock.hpp"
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
  /// and the board's 300 ms command lifetime sees several frames per period.
  std::chrono::milliseconds command_period{50};
  /// A drive command (set_command / set_sides) is sent for this long after the caller last set
  /// it, then replaced by STOP: a hung planner behind a live control loop stops the robot.
  /// The caller refreshes it every cycle. Range 1 ms .. 5 s.
  std::chrono::milliseconds command_lifetime{500};
  /// CONFIG is re-sent at this period until a STATUS shows its session (10 ms .. 5 s).
  std::chrono::milliseconds config_retry_period{200};
  /// Before any command: HEARTBEAT at this period (keeps the link visibly alive).
  std::chrono::milliseconds heartbeat_period{100};
  std::chrono::milliseconds reconnect_period{250};  ///< re-open attempts while the device is gone
  std::chrono::milliseconds status_timeout{300};    ///< no STATUS for this long: link_up() false
  /// Sent after every (re)connect and after a board reset; unset: the boot defaults (Config{})
  /// are sent, so that a reset is still recognised. Its `session` is chosen by the link.
  std::optional<motor::Config> config;
};

struct MotorLinkStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t status_received = 0;
  std::uint64_t status_lost = 0;       ///< gaps in the STATUS sequence numbers
  std::uint64_t opens = 0;             ///< successful opens (the first one included)
  std::uint64_t disconnects = 0;       ///< the device went away (read/write failed)
  motor::RxCounters rx;                ///< frames from the board rejected, by cause
  std::uint64_t unexpected = 0;        ///< valid frames of a host-to-board type
  std::uint64_t commands_expired = 0;  ///< drive commands not refreshed within command_lifetime
  std::uint64_t configs_sent = 0;
  /// A configured board reported another session (0: it rebooted to its boot defaults).
  std::uint64_t board_resets = 0;
  std::uint64_t configs_rejected = 0;  ///< STATUS said the board refused our CONFIG
  std::string last_error;
};

class MotorLink {
 public:
  using TimePoint = Clock::time_point;
  /// Throws std::invalid_argument naming an option out of its range. Every period and lifetime
  /// is measured on `clock` (a simulation's clock in a simulation); it must outlive the link.
  explicit MotorLink(MotorLinkOptions options, const Clock& clock = wall_clock());

  /// Body velocity (the explorer's output), valid for command_lifetime from this call: call it
  /// every control cycle. Non-finite values mean stop.
  void set_command(const WheelCommand& command);
  /// Per-side duty, -1..1, valid for command_lifetime like set_command. Non-finite: stop.
  void set_sides(double left, double right);
  /// STOP: ramp down (immediate = false) or zero the outputs at the next tick.
  void stop(bool immediate = false);
  /// Sends CONFIG now (if connected) and after every reconnect or board reset. A change of
  /// direction (invert masks) is applied with the robot at rest: drive commands are held (STOP
  /// is sent) until the board confirms it.
  void set_config(const motor::Config& config);

  /// One cycle: re-open if due, send what is due, read and parse for `max_wait` (sending on
  /// schedule meanwhile; bytes already arrived are read even with 0 ms). `max_wait` ends on the
  /// link's clock or the wall, whichever is first. Never throws on a device problem: that is
  /// counted and retried.
  void update(std::chrono::milliseconds max_wait);

  bool connected() const { return port_.is_open(); }
  /// A STATUS arrived within status_timeout.
  bool link_up() const;
  /// The board reported the session of our current CONFIG (it has our configuration).
  bool configured() const { return config_confirmed_; }
  const std::optional<motor::Status>& latest_status() const { return latest_status_; }
  const MotorLinkStats& stats() const { return stats_; }
  /// Called for each STATUS (from update()).
  void on_status(std::function<void(const motor::Status&)> callback) {
    status_callback_ = std::move(callback);
  }

 private:
  enum class Intent { kNone, kVelocity, kSides, kStop };
  void try_open(TimePoint now);
  void send_due(TimePoint now);
  void send_config_due(TimePoint now);
  void expire_command(TimePoint now);
  motor::Message command_message() const;
  void send(motor::Message message);
  void receive(std::span<const std::uint8_t> bytes, TimePoint now);
  void read_available(std::span<std::uint8_t> buffer, std::chrono::milliseconds wait);
  void check_session(const motor::Status& status);
  bool hold_drive() const;
  motor::Config wanted_config() const;
  void lost(const SerialError& e, TimePoint now);

  MotorLinkOptions options_;
  const Clock& clock_;
  SerialPort port_;
  motor::FrameParser parser_;
  MotorLinkStats stats_;

  Intent intent_ = Intent::kNone;
  motor::DriveVelocity velocity_;
  motor::DriveSides sides_;
  bool stop_immediate_ = false;
  bool intent_dirty_ = false;
  TimePoint command_set_at_{};
  bool config_dirty_ = false;
  bool config_confirmed_ = false;
  std::uint16_t session_ = 1;  ///< of the CONFIG we want in force; never 0
  /// What the board has, as far as we know (reset on open and on a detected board reset).
  std::optional<motor::Config> board_config_;
  TimePoint last_config_sent_{};
  std::optional<std::uint8_t> last_configs_rejected_;  ///< the board's count, last STATUS
  std::uint16_t next_seq_ = 0;
  std::uint16_t last_command_seq_ = 0;

  TimePoint next_open_{};
  TimePoint last_send_{};
  TimePoint last_status_time_{};
  std::optional<motor::Status> latest_status_;
  std::optional<std::uint16_t> last_status_seq_;
  std::function<void(const motor::Status&)> status_callback_;
};

}  // namespace rb5
