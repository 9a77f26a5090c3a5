#include "radio/rn2903_emulator.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "radio/airtime.hpp"
#include "radio/frame.hpp"

namespace rb5::radio {
namespace {

template <class T>
std::optional<T> parse_number(std::string_view text) {
  T value{};
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// Splits off the first space-separated word.
std::string_view next_word(std::string_view& rest) {
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  const std::size_t end = rest.find(' ');
  std::string_view word = rest.substr(0, end);
  rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
  return word;
}

}  // namespace

Rn2903Emulator::Rn2903Emulator(Rn2903EmulatorConfig config) : config_(std::move(config)) {
  if (!(config_.reset_ms >= 0.0 && config_.reset_ms <= 2000.0))
    throw std::invalid_argument("Rn2903EmulatorConfig::reset_ms " +
                                std::to_string(config_.reset_ms) + " is outside 0..2000");
  const auto firmware = parse_rn2903_version(config_.version);
  // `radio rxstop` and `radio get rssi` are in parser_commands.c from 1.0.5 on only.
  has_rxstop_ = !firmware || firmware->at_least(1, 0, 5);
  reset_to_defaults();
}

void Rn2903Emulator::reset_to_defaults() {
  // The module's power-on radio settings (DS40001811, radio get defaults).
  params_ = LoraParams{};
  params_.spreading_factor = 12;
  params_.bandwidth_khz = 125;
  params_.coding_rate_denominator = 5;
  params_.frequency_hz = 923'300'000;
  params_.tx_power_dbm = 2;
  params_.sync_word = 0x34;
  params_.preamble_symbols = 8;
  params_.crc_on = true;
  active_ = params_;
  fsk_ = false;
  watchdog_ms_ = 15000;
  state_ = State::idle;
  paused_ = false;
  last_snr_db_ = -128;
  last_rssi_dbm_ = -128;
}

std::string Rn2903Emulator::radio_set(std::string_view name, std::string_view value) {
  if (name == "mod") {
    if (value != "lora" && value != "fsk") return "invalid_param";
    fsk_ = value == "fsk";
    return "ok";
  }
  if (name == "freq") {
    const auto f = parse_number<std::uint32_t>(value);
    if (!f || *f < 902'000'000u || *f > 928'000'000u) return "invalid_param";
    params_.frequency_hz = *f;
    return "ok";
  }
  if (name == "sf") {
    if (value.size() < 3 || value.substr(0, 2) != "sf") return "invalid_param";
    const auto sf = parse_number<int>(value.substr(2));
    if (!sf || *sf < 7 || *sf > 12) return "invalid_param";
    params_.spreading_factor = *sf;
    return "ok";
  }
  if (name == "bw") {
    const auto bw = parse_number<int>(value);
    if (!bw || (*bw != 125 && *bw != 250 && *bw != 500)) return "invalid_param";
    params_.bandwidth_khz = *bw;
    return "ok";
  }
  if (name == "cr") {
    if (value.size() != 3 || value.substr(0, 2) != "4/" || value[2] < '5' || value[2] > '8')
      return "invalid_param";
    params_.coding_rate_denominator = value[2] - '0';
    return "ok";
  }
  if (name == "pwr") {
    // Parser_RadioSetOutputPwr: "The valid values for US915 are 2 to 17, and 20".
    const auto p = parse_number<int>(value);
    if (!p || *p < 2 || *p > 20 || *p == 18 || *p == 19) return "invalid_param";
    params_.tx_power_dbm = *p;
    return "ok";
  }
  if (name == "sync") {
    std::uint8_t sync = 0;
    const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), sync, 16);
    if (value.empty() || value.size() > 2 || ec != std::errc() ||
        ptr != value.data() + value.size())
      return "invalid_param";
    params_.sync_word = sync;
    return "ok";
  }
  if (name == "prlen") {
    const auto n = parse_number<std::uint16_t>(value);
    if (!n) return "invalid_param";
    params_.preamble_symbols = *n;
    return "ok";
  }
  if (name == "crc") {
    if (value != "on" && value != "off") return "invalid_param";
    params_.crc_on = value == "on";
    return "ok";
  }
  if (name == "wdt") {
    const auto n = parse_number<std::uint32_t>(value);
    if (!n) return "invalid_param";
    watchdog_ms_ = *n;
    return "ok";
  }
  if (name == "iqi") return value == "on" || value == "off" ? "ok" : "invalid_param";
  return "invalid_param";
}

std::string Rn2903Emulator::radio_get(std::string_view name) const {
  if (name == "snr") return std::to_string(last_snr_db_);
  if (name == "rssi") {
    if (!has_rxstop_) return "invalid_param";  // added in 1.0.5
    // An int8 (RADIO_GetPacketRSSI): below -128 dBm it wraps.
    return std::to_string(static_cast<int>(static_cast<std::int8_t>(last_rssi_dbm_)));
  }
  if (name == "mod") return fsk_ ? "fsk" : "lora";
  if (name == "freq") return std::to_string(params_.frequency_hz);
  if (name == "sf") return "sf" + std::to_string(params_.spreading_factor);
  if (name == "bw") return std::to_string(params_.bandwidth_khz);
  if (name == "cr") return params_.coding_rate_text();
  if (name == "pwr") return std::to_string(params_.tx_power_dbm);
  if (name == "prlen") return std::to_string(params_.preamble_symbols);
  if (name == "crc") return params_.crc_on ? "on" : "off";
  if (name == "wdt") return std::to_string(watchdog_ms_);
  if (name == "sync") {
    static constexpr char kDigits[] = "0123456789abcdef";
    return {kDigits[params_.sync_word >> 4], kDigits[params_.sync_word & 0xF]};
  }
  return "invalid_param";
}

Rn2903Emulator::Output Rn2903Emulator::on_bytes(std::string_view bytes, double now_ms) {
  Output out;
  if (mute_) return out;
  out.lines = update(now_ms);
  for (char c : bytes) {
    if (state_ == State::rebooting) {
      ++stats_.dropped_bytes;
    } else if (c == '\0') {
      input_.clear();  // a break: the command so far is dropped, the next byte is auto-baud
      autobaud_byte_next_ = true;
    } else if (autobaud_byte_next_) {
      autobaud_byte_next_ = false;
    } else {
      for (const auto& line : input_.feed(std::string_view(&c, 1))) {
        Output one = on_command(line, now_ms);
        out.lines.insert(out.lines.end(), one.lines.begin(), one.lines.end());
        if (one.transmit) out.transmit = std::move(one.transmit);
      }
    }
  }
  return out;
}

Rn2903Emulator::Output Rn2903Emulator::on_command(std::string_view line, double now_ms) {
  Output out;
  if (mute_) return out;
  // Time first: a transmission that has ended reports before the new command is handled.
  out.lines = update(now_ms);
  if (state_ == State::rebooting) {
    stats_.dropped_bytes += static_cast<int>(line.size()) + 2;
    return out;
  }
  std::string_view rest = line;
  const std::string_view group = next_word(rest);
  const std::string_view verb = next_word(rest);
  std::optional<std::string> answer = "invalid_param";
  if (group == "sys")
    answer = sys_command(verb, rest, now_ms, out);
  else if (group == "mac")
    answer = mac_command(verb);
  else if (group == "radio")
    answer = radio_command(verb, rest, now_ms, out);
  if (answer) {
    if (*answer == "busy") ++stats_.busy_replies;
    if (*answer == "invalid_param") ++stats_.invalid_param_replies;
    out.lines.push_back(std::move(*answer));
  }
  return out;
}

std::optional<std::string> Rn2903Emulator::sys_command(std::string_view verb, std::string_view rest,
                                                       double now_ms, Output& out) {
  if (verb == "reset") {
    // RESET() in Parser_SystemReboot, no reply: the banner comes from main() once it is up.
    reset_to_defaults();
    ++stats_.resets;
    input_.clear();
    state_ = State::rebooting;
    state_end_ms_ = now_ms + config_.reset_ms;
    for (auto& banner : update(now_ms)) out.lines.push_back(std::move(banner));  // reset_ms 0
    return std::nullopt;
  }
  if (verb == "get" && next_word(rest) == "ver") return config_.version;
  return "invalid_param";
}

std::string Rn2903Emulator::mac_command(std::string_view verb) {
  if (verb == "pause") {
    ++stats_.mac_pause_commands;
    paused_ = config_.mac_pause_ms > 0;
    return std::to_string(config_.mac_pause_ms);
  }
  if (verb == "resume") {
    paused_ = false;
    return "ok";
  }
  return "invalid_param";
}

std::string Rn2903Emulator::radio_command(std::string_view verb, std::string_view rest,
                                          double now_ms, Output& out) {
  if (verb == "set") {
    const std::string_view name = next_word(rest);
    const std::string_view value = next_word(rest);
    return rest.empty() ? radio_set(name, value) : "invalid_param";
  }
  if (verb == "get") return radio_get(next_word(rest));
  if (verb == "rxstop") {
    if (!has_rxstop_) return "invalid_param";  // not in 1.0.3's command table
    if (state_ == State::receiving) state_ = State::idle;
    return "ok";
  }
  if (verb == "tx") {
    const std::string_view hex = next_word(rest);
    const auto bytes = from_hex(hex);
    if (hex.empty() || !rest.empty() || !bytes || bytes->size() > 255) return "invalid_param";
    if (!paused_ || state_ != State::idle) return "busy";
    start_transmit(*bytes, now_ms, out);
    return "ok";
  }
  if (verb == "rx") {
    const auto window = parse_number<std::uint16_t>(next_word(rest));
    if (!window || !rest.empty()) return "invalid_param";
    if (!paused_ || state_ != State::idle) return "busy";
    active_ = params_;
    state_ = State::receiving;
    rx_since_ms_ = now_ms;
    // rx 0 listens until a frame arrives or the watchdog (if set) runs out; rx N for N symbols.
    if (*window > 0)
      state_end_ms_ = now_ms + *window * symbol_time_ms(active_);
    else
      state_end_ms_ =
          watchdog_ms_ > 0 ? now_ms + watchdog_ms_ : std::numeric_limits<double>::infinity();
    return "ok";
  }
  return "invalid_param";
}

void Rn2903Emulator::start_transmit(std::vector<std::uint8_t> payload, double now_ms, Output& out) {
  active_ = params_;
  AirFrame frame;
  frame.airtime_ms = airtime_ms(active_, payload.size());
  frame.payload = std::move(payload);
  frame.params = active_;
  frame.start_ms = now_ms;
  frame.crc_on = active_.crc_on;
  state_ = State::transmitting;
  state_end_ms_ = now_ms + frame.airtime_ms;
  last_tx_end_ms_ = state_end_ms_;
  tx_fails_ = failing_tx_ > 0;
  // The radio watchdog runs during a transmission too (RADIO_Transmit): shorter than the time
  // on air, it cuts the frame and the module answers radio_err.
  if (watchdog_ms_ > 0 && watchdog_ms_ < frame.airtime_ms) {
    tx_fails_ = true;
    state_end_ms_ = now_ms + watchdog_ms_;
  }
  if (failing_tx_ > 0) {
    --failing_tx_;
  } else {
    out.transmit = std::move(frame);
    ++stats_.frames_sent;
  }
}

std::vector<std::string> Rn2903Emulator::update(double now_ms) {
  std::vector<std::string> lines;
  if (mute_) return lines;
  lines.swap(injected_);
  if (state_ == State::rebooting && now_ms >= state_end_ms_) {
    state_ = State::idle;
    if (dropped_banners_ > 0)
      --dropped_banners_;
    else
      lines.push_back(config_.banner_noise + config_.version);
  } else if (state_ == State::transmitting && now_ms >= state_end_ms_) {
    state_ = State::idle;
    lines.push_back(tx_fails_ ? "radio_err" : "radio_tx_ok");
  } else if (state_ == State::receiving && now_ms >= state_end_ms_) {
    state_ = State::idle;
    lines.push_back("radio_err");
  }
  return lines;
}

std::vector<std::string> Rn2903Emulator::on_air_frame(const AirFrame& frame, double rssi_dbm,
                                                      double snr_db, double now_ms) {
  std::vector<std::string> lines = update(now_ms);
  if (mute_) return lines;
  const LoraParams& p = active_;  // as they were when `radio rx` started
  const bool same_settings = !fsk_ && frame.params.frequency_hz == p.frequency_hz &&
                             frame.params.spreading_factor == p.spreading_factor &&
                             frame.params.bandwidth_khz == p.bandwidth_khz &&
                             frame.params.sync_word == p.sync_word;
  if (state_ != State::receiving || rx_since_ms_ > frame.start_ms || !same_settings) {
    ++stats_.frames_missed;
    if (state_ == State::transmitting || last_tx_end_ms_ > frame.start_ms)
      ++stats_.missed_transmitting;
    else if (state_ != State::receiving)
      ++stats_.missed_idle;
    else if (rx_since_ms_ > frame.start_ms)
      ++stats_.missed_late_listen;
    return lines;
  }
  state_ = State::idle;  // rx 0 ends with the first frame received
  // RADIO_RxDone: with `crc on`, a frame whose header says it has no CRC is an error.
  if (p.crc_on && !frame.crc_on) {
    ++stats_.crc_errors;
    lines.push_back("radio_err");
    return lines;
  }
  last_rssi_dbm_ = static_cast<int>(std::lround(rssi_dbm));
  last_snr_db_ = static_cast<int>(std::lround(snr_db));
  ++stats_.frames_received;
  lines.push_back("radio_rx  " + to_hex(frame.payload));
  return lines;
}

}  // namespace rb5::radio
