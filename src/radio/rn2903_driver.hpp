// RN2903 in raw radio mode over a serial port (57600 8N1, "\r\n"): the authors' `mac pause`,
// `radio set ...`, `radio tx`, `radio rx 0`, made robust: every reply is checked, `busy`,
// `invalid_param`, `radio_err` and silence are failures, `mac pause` is renewed before it runs
// out, and after repeated failures the module is reset (`sys reset`) and configured again.
// Adapter layer: the reply parsing is in rn2903_reply.hpp (pure, fuzzed).
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>

#include "radio/frame_transport.hpp"
#include "radio/lora_params.hpp"
#include "radio/rn2903_reply.hpp"
#include "serial/serial_port.hpp"

namespace rb5::radio {

/// Raised when the module cannot be brought up; the message names the command and the reply.
class Rn2903Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Rn2903DriverConfig {
  LoraParams lora;
  std::uint32_t watchdog_ms =
      0;  ///< `radio set wdt`; 0: rx 0 waits forever (our timeouts cover hangs)
  std::chrono::milliseconds reply_timeout{300};
  std::chrono::milliseconds reset_timeout{1500};  ///< for the version line after `sys reset`
  std::chrono::milliseconds tx_margin{300};       ///< waited beyond the airtime for radio_tx_ok
  int max_consecutive_failures = 3;               ///< then `sys reset` and configure again
  double pause_renew_fraction = 0.5;              ///< renew `mac pause` after this share of it
};

enum class TxStatus { sent, busy, invalid_param, radio_err, timeout, not_ready };
const char* to_string(TxStatus status);

struct Rn2903Stats {
  int frames_sent = 0;
  int frames_received = 0;
  int tx_failures = 0;
  int timeouts = 0;
  int busy_replies = 0;
  int unexpected_lines = 0;
  int mac_pauses = 0;
  int resets = 0;
};

class Rn2903Driver : public FrameTransport {
 public:
  /// `port` must be open at 57600 baud and outlive the driver.
  Rn2903Driver(SerialPort& port, Rn2903DriverConfig config);

  /// Resets and configures the module. Throws Rn2903Error (or SerialError).
  void start();
  TxStatus transmit(std::span<const std::uint8_t> payload);
  bool send(std::span<const std::uint8_t> frame) override {
    return transmit(frame) == TxStatus::sent;
  }
  std::optional<ReceivedFrame> receive(std::chrono::milliseconds timeout) override;

  const std::string& version() const { return version_; }
  const Rn2903Stats& stats() const { return stats_; }
  const Rn2903DriverConfig& config() const { return config_; }

 private:
  using Clock = std::chrono::steady_clock;
  void configure();
  void send_line(const std::string& line);
  /// The next reply line before `deadline`; radio_rx / radio_err lines from a running receive
  /// are consumed on the way (frames kept in pending_).
  std::optional<Rn2903Reply> next_reply(Clock::time_point deadline);
  std::optional<std::string> next_line(Clock::time_point deadline);
  Rn2903Reply command(const std::string& line);
  void expect_ok(const std::string& line);
  bool ensure_paused();
  bool start_listening();
  bool stop_listening();
  void fill_signal(ReceivedFrame& frame);
  void note_failure();
  bool recover();

  SerialPort& port_;
  Rn2903DriverConfig config_;
  LineAssembler assembler_;
  std::deque<std::string> lines_;
  std::deque<ReceivedFrame> pending_;
  bool ready_ = false;
  bool listening_ = false;
  bool paused_ = false;
  Clock::time_point pause_renew_at_{};
  int consecutive_failures_ = 0;
  std::string version_;
  Rn2903Stats stats_;
};

}  // namespace rb5::radio
