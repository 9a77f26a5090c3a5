// A software RN2903 in raw radio mode: takes the UART's bytes, answers the way the module does and
// hands its transmissions to a channel. Pure (time is a parameter, no I/O); the pseudo-terminal
// host (rn2903_emulator_host.hpp) moves bytes and drives time. What it does is checked against
// Microchip's firmware source (github MicrochipTech/RN2xx3_LORAWAN_FIRMWARE, RN2903NA 1.0.3 and
// 1.0.5): see docs/radio-protocol.md, "Emulator".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "radio/lora_params.hpp"
#include "radio/rn2903_reply.hpp"

namespace rb5::radio {

/// Banners of the two firmware versions in the field (parser/parser.c HW_STR, VER_STR).
inline constexpr const char* kRn2903Firmware105 = "RN2903 1.0.5 Nov 06 2018 10:45:27";
inline constexpr const char* kRn2903Firmware103 = "RN2903 1.0.3 Aug 10 2017 10:43:22";

struct Rn2903EmulatorConfig {
  /// The banner of `sys reset` and `sys get ver`; its version decides the commands: below 1.0.5
  /// there is no `radio rxstop` and no `radio get rssi` (both answer `invalid_param`).
  std::string version = kRn2903Firmware105;
  /// What `mac pause` answers (ms); the idle module answers 4294967245 (UINT32_MAX - 50). The
  /// pause is a flag (LORAWAN_Pause in lorawan.c): it holds until `mac resume` or a reset, whatever
  /// the number says.
  std::uint32_t mac_pause_ms = 4294967245u;
  /// `sys reset` reboots the module: nothing is heard and bytes sent meanwhile are lost for this
  /// long, then it prints its banner. 0..2000 ms; about 200-300 ms on the real module.
  double reset_ms = 250.0;
  /// Printed before the banner after a reset (UART noise at power-up, e.g. "\x00").
  std::string banner_noise;
};

/// A frame on air as the channel sees it.
struct AirFrame {
  std::vector<std::uint8_t> payload;
  LoraParams params;
  double start_ms = 0.0;
  double airtime_ms = 0.0;
  bool crc_on = true;
};

struct EmulatorStats {
  int mac_pause_commands = 0;
  int resets = 0;
  int frames_sent = 0;
  int frames_received = 0;
  int frames_missed = 0;  ///< arrived while not listening, or with other settings
  /// Why, of frames_missed: this module was on air itself during the frame (half duplex), idle
  /// (not re-armed yet), or started listening after the frame had started.
  int missed_transmitting = 0;
  int missed_idle = 0;
  int missed_late_listen = 0;
  int busy_replies = 0;
  int invalid_param_replies = 0;
  int crc_errors = 0;     ///< frames without CRC heard with `crc on`: answered `radio_err`
  int dropped_bytes = 0;  ///< sent while rebooting after `sys reset`
};

class Rn2903Emulator {
 public:
  explicit Rn2903Emulator(Rn2903EmulatorConfig config = {});

  struct Output {
    std::vector<std::string> lines;    ///< replies, each to be sent followed by "\r\n"
    std::optional<AirFrame> transmit;  ///< a frame that starts on air now
  };
  /// Bytes from the UART at time now_ms: split into command lines at "\r\n". A 0x00 byte
  /// stands for a break (a 0x00 at a lower baud rate is a framing error): the module drops the
  /// command it was receiving and takes the next byte (0x55) for auto-baud detection
  /// (EUSART1_Receive_ISR in eusart1.c).
  Output on_bytes(std::string_view bytes, double now_ms);
  /// One command line (without "\r\n") at time now_ms.
  Output on_command(std::string_view line, double now_ms);
  /// Lets time pass: finishes transmissions, runs out receive windows and the watchdog.
  std::vector<std::string> update(double now_ms);
  /// A frame from the channel reaching this module's antenna at now_ms (its end) with the
  /// given signal. Received only when listening since before it started, with equal settings.
  std::vector<std::string> on_air_frame(const AirFrame& frame, double rssi_dbm, double snr_db,
                                        double now_ms);

  /// Fault injection: the next `count` transmissions end in `radio_err`.
  void fail_next_transmissions(int count) { failing_tx_ = count; }
  /// Fault injection: a hung module that answers nothing (not even `sys reset`) until
  /// set_mute(false), which stands for a power cycle.
  void set_mute(bool mute) { mute_ = mute; }
  /// Fault injection: the next `count` reboots print no banner (a module still asleep, noise).
  void drop_next_banners(int count) { dropped_banners_ = count; }
  /// Fault injection: the module prints `line` at the next update(), as a late asynchronous line
  /// (`radio_tx_ok`, `radio_err`, `radio_rx  ..`) or a late reply would come.
  void inject_line(std::string line) { injected_.push_back(std::move(line)); }

  const LoraParams& params() const { return params_; }
  const EmulatorStats& stats() const { return stats_; }
  bool listening() const { return state_ == State::receiving; }
  bool transmitting() const { return state_ == State::transmitting; }
  bool rebooting() const { return state_ == State::rebooting; }
  /// Firmware 1.0.5 or later: `radio rxstop` and `radio get rssi` exist.
  bool has_rxstop() const { return has_rxstop_; }

 private:
  enum class State { idle, transmitting, receiving, rebooting };
  void reset_to_defaults();
  std::string radio_set(std::string_view name, std::string_view value);
  std::string radio_get(std::string_view name) const;
  /// The reply to a command of each group; nullopt: none (`sys reset`).
  std::optional<std::string> sys_command(std::string_view verb, std::string_view rest,
                                         double now_ms, Output& out);
  std::string mac_command(std::string_view verb);
  std::string radio_command(std::string_view verb, std::string_view rest, double now_ms,
                            Output& out);
  void start_transmit(std::vector<std::uint8_t> payload, double now_ms, Output& out);

  Rn2903EmulatorConfig config_;
  bool has_rxstop_ = true;
  LineAssembler input_;
  bool autobaud_byte_next_ = false;
  /// The settings as `radio set` left them; copied to active_ when a tx or rx starts
  /// (RADIO_WriteConfiguration in radio_driver_SX1276.c), so a change reaches the air only then.
  LoraParams params_;
  LoraParams active_;
  bool fsk_ = false;
  std::uint32_t watchdog_ms_ = 15000;
  State state_ = State::idle;
  double state_end_ms_ = 0.0;  ///< tx end, rx window end or watchdog, whichever applies
  double rx_since_ms_ = 0.0;
  double last_tx_end_ms_ = -1e300;  ///< for the stats: a frame missed while on air itself
  bool tx_fails_ = false;
  bool paused_ = false;
  int last_snr_db_ = -128;
  int last_rssi_dbm_ = -128;
  int failing_tx_ = 0;
  bool mute_ = false;
  int dropped_banners_ = 0;
  std::vector<std::string> injected_;
  EmulatorStats stats_;
};

}  // namespace rb5::radio
