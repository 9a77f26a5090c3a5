// A software RN2903 in raw radio mode: takes command lines, answers the way the module does and
// hands its transmissions to a channel. Pure (time is a parameter, no I/O); the pseudo-terminal
// host (rn2903_emulator_host.hpp) moves bytes and drives time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "radio/lora_params.hpp"

namespace rb5::radio {

struct Rn2903EmulatorConfig {
  std::string version = "RN2903 1.0.5 Nov 06 2018 10:45:27";
  /// What `mac pause` answers (ms); the real module answers up to 4294967245. After it runs out
  /// the LoRaWAN stack is back and radio commands answer `busy`.
  std::uint32_t mac_pause_ms = 4294967245u;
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
  int busy_replies = 0;
  int invalid_param_replies = 0;
};

class Rn2903Emulator {
 public:
  explicit Rn2903Emulator(Rn2903EmulatorConfig config = {});

  struct Output {
    std::vector<std::string> lines;    ///< replies, each to be sent followed by "\r\n"
    std::optional<AirFrame> transmit;  ///< a frame that starts on air now
  };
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

  const LoraParams& params() const { return params_; }
  const EmulatorStats& stats() const { return stats_; }
  bool listening() const { return state_ == State::receiving; }
  bool transmitting() const { return state_ == State::transmitting; }

 private:
  enum class State { idle, transmitting, receiving };
  void reset_to_defaults();
  std::string radio_set(std::string_view name, std::string_view value);
  std::string radio_get(std::string_view name) const;
  bool mac_paused(double now_ms) const { return paused_ && now_ms < pause_end_ms_; }

  Rn2903EmulatorConfig config_;
  LoraParams params_;
  bool fsk_ = false;
  std::uint32_t watchdog_ms_ = 15000;
  State state_ = State::idle;
  double state_end_ms_ = 0.0;  ///< tx end, rx window end or watchdog, whichever applies
  double rx_since_ms_ = 0.0;
  bool tx_fails_ = false;
  bool paused_ = false;
  double pause_end_ms_ = 0.0;
  int last_snr_db_ = -128;
  int last_rssi_dbm_ = -128;
  int failing_tx_ = 0;
  bool mute_ = false;
  EmulatorStats stats_;
};

}  // namespace rb5::radio
