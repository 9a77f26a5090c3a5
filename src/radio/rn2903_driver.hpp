// RN2903 in raw radio mode over a serial port (57600 8N1, "\r\n"): the authors' `mac pause`,
// `radio set ...`, `radio tx`, `radio rx 0`, made robust: every reply is checked, `busy`,
// `invalid_param`, `radio_err` and silence are failures, the lines the module sends on its own
// (`radio_rx`, `radio_err`, `radio_tx_ok`) are never taken for a command's reply, and after
// repeated failures the module is woken, reset (`sys reset`) and configured again. Firmware below
// 1.0.5 has no `radio rxstop` and no `radio get rssi`: there a radio watchdog ends each receive.
// Adapter layer: the reply parsing is in rn2903_reply.hpp (pure, fuzzed). Checked against
// Microchip's firmware source: docs/radio-protocol.md, "RN2903 driver".
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/clock.hpp"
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

/// The only rate the RN2903 talks (8N1); the driver refuses a port opened at another.
inline constexpr int kRn2903Baud = 57600;

struct Rn2903DriverConfig {
  LoraParams lora;  ///< tx_power_dbm: 2..17 or 20 (`radio set pwr` refuses 18 and 19)
  /// `radio set wdt` on firmware 1.0.5 and later; 0: rx 0 waits forever (our timeouts cover
  /// hangs). Else at least the longest frame's time on air: the watchdog cuts transmissions too.
  std::uint32_t watchdog_ms = 0;
  /// Firmware below 1.0.5 (no `radio rxstop`): `radio set wdt` ends each `radio rx 0` after this
  /// long, and a transmission waits for that `radio_err`. Raised to the longest frame's time on
  /// air + tx_margin when shorter. 50..60000 ms.
  std::uint32_t legacy_rx_watchdog_ms = 250;
  std::chrono::milliseconds reply_timeout{300};
  std::chrono::milliseconds reset_timeout{1500};  ///< for the version line after `sys reset`
  std::chrono::milliseconds tx_margin{300};       ///< waited beyond the airtime for radio_tx_ok
  /// Before `sys reset`: after the wake-up bytes (0x00, 0x55, "\r\n") whatever the module
  /// answers is read and dropped until it is quiet this long. 5..1000 ms.
  std::chrono::milliseconds wake_quiet{30};
  int max_consecutive_failures = 3;  ///< then `sys reset` and configure again
};

enum class TxStatus { sent, busy, invalid_param, radio_err, timeout, not_ready };
const char* to_string(TxStatus status);

struct Rn2903Stats {
  int frames_sent = 0;
  int frames_received = 0;
  int tx_failures = 0;
  int timeouts = 0;
  int busy_replies = 0;
  int unexpected_lines = 0;   ///< replies nobody waited for (late, after a timeout) and garbage
  int stray_async_lines = 0;  ///< radio_tx_ok / radio_err when neither sending nor listening
  int mac_pauses = 0;
  int resets = 0;
  int wake_retries = 0;    ///< `sys reset` attempts that got no banner and were tried again
  int rearm_failures = 0;  ///< `radio rx 0` after a frame not answered `ok` (retried later)
};

class Rn2903Driver : public FrameTransport {
 public:
  /// `port` must be open at 57600 baud (checked by start()) and outlive the driver. Throws
  /// Rn2903Error naming the bad setting. Reply, reset and airtime timeouts are measured on
  /// `clock` (a simulation's clock in a simulation; it must outlive the driver).
  Rn2903Driver(SerialPort& port, Rn2903DriverConfig config, const Clock& clock = wall_clock());

  /// Wakes, resets and configures the module. Throws Rn2903Error (or SerialError).
  void start();
  TxStatus transmit(std::span<const std::uint8_t> payload);
  bool send(std::span<const std::uint8_t> frame) override {
    return transmit(frame) == TxStatus::sent;
  }
  /// The caller's hold on `clock` (the driver's) is kept through the commands that put the frame
  /// on air and lifted only while it is on air: no simulated time passes between the caller's
  /// hand-over and the start of the frame.
  bool send_held(std::span<const std::uint8_t> frame, const Clock& clock) override;
  std::optional<ReceivedFrame> receive(std::chrono::milliseconds timeout) override;

  /// The banner from "RN2903" on, e.g. "RN2903 1.0.5 Nov 06 2018 10:45:27".
  const std::string& version() const { return version_; }
  /// The firmware read by `sys get ver` at start.
  const Rn2903Version& firmware() const { return firmware_; }
  /// 1.0.5 or later: `radio rxstop` and `radio get rssi` exist.
  bool has_rxstop() const { return firmware_.at_least(1, 0, 5); }
  const Rn2903Stats& stats() const { return stats_; }
  const Rn2903DriverConfig& config() const { return config_; }

 private:
  using TimePoint = Clock::time_point;
  void reset_module();
  bool wake_and_reset(std::string& what_happened);
  void read_firmware();
  void configure();
  std::uint32_t effective_watchdog_ms() const;
  /// `held` (may be null): the caller's hold, lifted while the frame is on air.
  TxStatus transmit(std::span<const std::uint8_t> payload, const Clock* held);
  void send_line(const std::string& line);
  /// Takes the lines already received: asynchronous ones are handled, stale replies dropped.
  void drain();
  /// radio_rx / radio_err / radio_tx_ok: the module's own lines, never a command's reply.
  bool take_async(const Rn2903Reply& reply);
  /// The next command reply before `deadline`; asynchronous lines are taken on the way.
  std::optional<Rn2903Reply> next_reply(TimePoint deadline);
  std::optional<std::string> next_line(TimePoint deadline);
  Rn2903Reply command(const std::string& line);
  void expect_ok(const std::string& line);
  bool ensure_paused();
  bool start_listening();
  bool stop_listening();
  /// After a frame sent or received (1.0.5 and later): `radio rx 0` at once, so that the module
  /// is deaf only while it transmits and for the serial commands around a frame, not until the
  /// caller's next receive(). A half-duplex peer's answer often starts within one turnaround.
  void rearm();
  void fill_signal(ReceivedFrame& frame);
  void note_failure();
  bool recover();

  SerialPort& port_;
  Rn2903DriverConfig config_;
  const Clock& clock_;
  LineAssembler assembler_;
  std::deque<std::string> lines_;
  std::deque<ReceivedFrame> pending_;
  bool ready_ = false;
  bool listening_ = false;
  bool paused_ = false;
  bool transmitting_ = false;          ///< `radio tx` answered ok, its result not seen yet
  std::optional<TxStatus> tx_result_;  ///< radio_tx_ok -> sent, radio_err -> radio_err
  int consecutive_failures_ = 0;
  std::string version_;
  Rn2903Version firmware_;
  Rn2903Stats stats_;
};

}  // namespace rb5::radio
