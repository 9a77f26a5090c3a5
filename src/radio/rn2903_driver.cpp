#include "radio/rn2903_driver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "radio/airtime.hpp"
#include "radio/frame.hpp"

namespace rb5::radio {

const char* to_string(TxStatus status) {
  switch (status) {
    case TxStatus::sent:
      return "sent";
    case TxStatus::busy:
      return "busy";
    case TxStatus::invalid_param:
      return "invalid_param";
    case TxStatus::radio_err:
      return "radio_err";
    case TxStatus::timeout:
      return "timeout";
    case TxStatus::not_ready:
      return "not_ready";
  }
  return "unknown";
}

namespace {

/// Empty when the settings are valid, else what is wrong.
std::string validate(const Rn2903DriverConfig& c) {
  if (auto error = c.lora.validate(); !error.empty()) return error;
  if (c.lora.tx_power_dbm == 18 || c.lora.tx_power_dbm == 19)
    return "power " + std::to_string(c.lora.tx_power_dbm) +
           " dBm: the RN2903 takes 2..17 or 20 dBm ('radio set pwr' answers invalid_param)";
  const double longest_ms = airtime_ms(c.lora, kMaxRadioPayload);
  if (c.watchdog_ms != 0 && c.watchdog_ms < longest_ms)
    return "watchdog_ms " + std::to_string(c.watchdog_ms) + " is shorter than a " +
           std::to_string(kMaxRadioPayload) + "-byte frame's time on air (" +
           std::to_string(static_cast<int>(std::ceil(longest_ms))) +
           " ms): the watchdog would cut transmissions";
  if (c.legacy_rx_watchdog_ms < 50 || c.legacy_rx_watchdog_ms > 60000)
    return "legacy_rx_watchdog_ms " + std::to_string(c.legacy_rx_watchdog_ms) +
           " is outside 50..60000";
  if (c.wake_quiet < std::chrono::milliseconds(5) || c.wake_quiet > std::chrono::seconds(1))
    return "wake_quiet " + std::to_string(c.wake_quiet.count()) + " ms is outside 5..1000";
  return {};
}

std::string printable(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out.push_back(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      out += hex;
    }
  }
  return out;
}

}  // namespace

Rn2903Driver::Rn2903Driver(SerialPort& port, Rn2903DriverConfig config, const Clock& clock)
    : port_(port), config_(std::move(config)), clock_(clock) {
  if (auto error = validate(config_); !error.empty()) throw Rn2903Error(error);
}

void Rn2903Driver::send_line(const std::string& line) {
  const std::string framed = line + "\r\n";
  port_.write(std::span(reinterpret_cast<const std::uint8_t*>(framed.data()), framed.size()));
}

std::optional<std::string> Rn2903Driver::next_line(TimePoint deadline) {
  std::array<std::uint8_t, 600> buffer{};
  while (lines_.empty()) {
    const auto now = clock_.now();
    // At the deadline the port is still read once without waiting: receive(0 ms) (a polling
    // caller) takes what has arrived instead of never reading.
    const bool last = now >= deadline;
    const auto wait = last ? std::chrono::milliseconds(0)
                           : std::min(std::chrono::ceil<std::chrono::milliseconds>(deadline - now),
                                      clock_.wait_slice());
    const std::size_t n = port_.read_some(buffer, wait);
    for (auto& line :
         assembler_.feed(std::string_view(reinterpret_cast<const char*>(buffer.data()), n)))
      lines_.push_back(std::move(line));
    if (last) break;
  }
  if (lines_.empty()) return std::nullopt;
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

bool Rn2903Driver::take_async(const Rn2903Reply& reply) {
  switch (reply.kind) {
    case ReplyKind::radio_rx:
      // A frame, even one that comes late: kept for receive().
      listening_ = false;
      ++stats_.frames_received;
      pending_.push_back(ReceivedFrame{reply.data, std::nullopt, std::nullopt});
      return true;
    case ReplyKind::radio_err:
      if (transmitting_) {
        transmitting_ = false;
        tx_result_ = TxStatus::radio_err;
      } else if (listening_) {
        listening_ = false;  // the watchdog, or a frame with a bad CRC
      } else {
        ++stats_.stray_async_lines;
      }
      return true;
    case ReplyKind::radio_tx_ok:
      if (transmitting_) {
        transmitting_ = false;
        tx_result_ = TxStatus::sent;
      } else {
        ++stats_.stray_async_lines;  // e.g. after a transmission we gave up waiting for
      }
      return true;
    default:
      return false;
  }
}

void Rn2903Driver::drain() {
  std::array<std::uint8_t, 600> buffer{};
  for (;;) {
    const std::size_t n = port_.read_some(buffer, std::chrono::milliseconds(0));
    if (n == 0) break;
    for (auto& line :
         assembler_.feed(std::string_view(reinterpret_cast<const char*>(buffer.data()), n)))
      lines_.push_back(std::move(line));
  }
  while (!lines_.empty()) {
    const std::string line = std::move(lines_.front());
    lines_.pop_front();
    if (line.empty()) continue;
    // A reply to a command we stopped waiting for would be taken for the next one's.
    if (!take_async(parse_rn2903_reply(line))) ++stats_.unexpected_lines;
  }
}

std::optional<Rn2903Reply> Rn2903Driver::next_reply(TimePoint deadline) {
  for (;;) {
    const auto line = next_line(deadline);
    if (!line) return std::nullopt;
    if (line->empty()) continue;
    Rn2903Reply reply = parse_rn2903_reply(*line);
    if (take_async(reply)) continue;
    return reply;
  }
}

Rn2903Reply Rn2903Driver::command(const std::string& line) {
  // The module answers a command within a few ms (UART time): on a simulated clock that is no
  // simulated time, whatever this thread's wall-time delay.
  const ClockHold hold(clock_);
  drain();
  send_line(line);
  const auto reply = next_reply(clock_.now() + config_.reply_timeout);
  if (!reply) {
    ++stats_.timeouts;
    Rn2903Reply timeout;
    timeout.kind = ReplyKind::malformed;
    timeout.error = "no reply within " + std::to_string(config_.reply_timeout.count()) + " ms";
    return timeout;
  }
  if (reply->kind == ReplyKind::busy) ++stats_.busy_replies;
  return *reply;
}

void Rn2903Driver::expect_ok(const std::string& line) {
  const Rn2903Reply reply = command(line);
  if (reply.kind != ReplyKind::ok)
    throw Rn2903Error("'" + line + "' answered " +
                      (reply.kind == ReplyKind::malformed ? reply.error : to_string(reply.kind)) +
                      (reply.text.empty() ? "" : " '" + reply.text + "'") + " (firmware " +
                      (version_.empty() ? "unknown" : version_) + ")");
}

bool Rn2903Driver::wake_and_reset(std::string& what_happened) {
  // As the field libraries do (TheThingsNetwork arduino-device-lib autoBaud(), jpmeijers
  // rn2xx3::autobaud()): 0x00 (a break if the module is at another rate: it then takes 0x55 for
  // auto-baud), 0x55, and "\r\n" to end whatever junk sits in its command buffer; its answer
  // (invalid_param) is read and dropped until the line is quiet.
  static constexpr std::uint8_t kWake[] = {0x00, 0x55, '\r', '\n'};
  port_.write(kWake);
  std::array<std::uint8_t, 600> buffer{};
  std::size_t dropped = 0;
  const auto drain_end = clock_.now() + 20 * config_.wake_quiet;
  while (clock_.now() < drain_end) {
    const std::size_t n = port_.read_some(buffer, config_.wake_quiet);
    if (n == 0) break;
    dropped += n;
  }
  lines_.clear();
  assembler_.clear();
  send_line("sys reset");
  // The module reboots (about 0.2-0.3 s, bytes sent meanwhile are lost) and prints its banner.
  const auto deadline = clock_.now() + config_.reset_timeout;
  std::string seen;
  for (;;) {
    const auto line = next_line(deadline);
    if (!line) break;
    if (line->empty()) continue;
    const Rn2903Reply reply = parse_rn2903_reply(*line);
    if (reply.kind == ReplyKind::version) {
      version_ = reply.text;
      return true;
    }
    if (reply.kind == ReplyKind::other && reply.text.rfind("RN", 0) == 0)
      throw Rn2903Error("module on " + port_.options().device + " is '" + reply.text +
                        "', not an RN2903 (US915)");
    if (seen.size() < 120) seen += (seen.empty() ? "" : " | ") + printable(*line);
  }
  what_happened = "no banner within " + std::to_string(config_.reset_timeout.count()) +
                  " ms after 'sys reset' (wake-up answered " + std::to_string(dropped) +
                  " bytes; then " + (seen.empty() ? "nothing" : "'" + seen + "'") + ")";
  return false;
}

void Rn2903Driver::reset_module() {
  std::string first, second;
  if (wake_and_reset(first)) return;
  ++stats_.wake_retries;
  if (wake_and_reset(second)) return;
  throw Rn2903Error("RN2903 on " + port_.options().device + " did not come back after 'sys reset'" +
                    ", tried twice (is an RN2903 at 57600 baud there?): 1st: " + first +
                    "; 2nd: " + second);
}

void Rn2903Driver::read_firmware() {
  // The module takes commands again: `sys get ver` confirms it and names the firmware.
  const Rn2903Reply ver = command("sys get ver");
  if (ver.kind != ReplyKind::version)
    throw Rn2903Error("'sys get ver' on " + port_.options().device + " answered " +
                      (ver.kind == ReplyKind::malformed ? ver.error : "'" + ver.text + "'") +
                      " after the reset");
  version_ = ver.text;
  const auto firmware = parse_rn2903_version(version_);
  if (!firmware)
    throw Rn2903Error("cannot read the firmware version in '" + version_ + "' from " +
                      port_.options().device);
  if (firmware->band == "AS923")
    throw Rn2903Error("module on " + port_.options().device + " runs '" + version_ +
                      "', the AS923 band plan; the settings here are US915 (" +
                      std::to_string(config_.lora.frequency_hz) +
                      " Hz): use an RN2903 with the US915 (RN2903NA) firmware");
  firmware_ = *firmware;
}

void Rn2903Driver::start() {
  ready_ = false;
  listening_ = false;
  transmitting_ = false;
  paused_ = false;
  if (port_.options().baud != kRn2903Baud)
    throw Rn2903Error(port_.options().device + " is open at " +
                      std::to_string(port_.options().baud) + " baud; the RN2903 talks " +
                      std::to_string(kRn2903Baud) + " 8N1 only");
  reset_module();
  read_firmware();
  configure();
  ready_ = true;
  consecutive_failures_ = 0;
}

std::uint32_t Rn2903Driver::effective_watchdog_ms() const {
  if (has_rxstop()) return config_.watchdog_ms;
  // It must outlast the longest transmission, which it would cut.
  const auto longest = static_cast<std::uint32_t>(
      std::ceil(airtime_ms(config_.lora, kMaxRadioPayload)) + config_.tx_margin.count());
  return std::max(config_.legacy_rx_watchdog_ms, longest);
}

void Rn2903Driver::configure() {
  const LoraParams& p = config_.lora;
  if (!ensure_paused()) throw Rn2903Error("'mac pause' did not pause the LoRaWAN stack");
  char sync[3];
  std::snprintf(sync, sizeof sync, "%02x", static_cast<unsigned>(p.sync_word));
  expect_ok("radio set mod lora");
  expect_ok("radio set freq " + std::to_string(p.frequency_hz));
  expect_ok("radio set sf sf" + std::to_string(p.spreading_factor));
  expect_ok("radio set bw " + std::to_string(p.bandwidth_khz));
  expect_ok("radio set cr " + p.coding_rate_text());
  expect_ok("radio set pwr " + std::to_string(p.tx_power_dbm));
  expect_ok(std::string("radio set sync ") + sync);
  expect_ok("radio set prlen " + std::to_string(p.preamble_symbols));
  expect_ok(std::string("radio set crc ") + (p.crc_on ? "on" : "off"));
  expect_ok("radio set wdt " + std::to_string(effective_watchdog_ms()));
}

bool Rn2903Driver::ensure_paused() {
  // A flag in the firmware (LORAWAN_Pause): it holds until `mac resume` or a reset, so one
  // `mac pause` after each reset is enough, whatever number it answers.
  if (paused_) return true;
  if (!stop_listening()) return false;
  const Rn2903Reply reply = command("mac pause");
  ++stats_.mac_pauses;
  // The reply is the pause in ms; 0 means the LoRaWAN stack could not be paused.
  paused_ = reply.kind == ReplyKind::number && reply.number > 0;
  return paused_;
}

bool Rn2903Driver::start_listening() {
  if (listening_) return true;
  const Rn2903Reply reply = command("radio rx 0");
  if (reply.kind != ReplyKind::ok) return false;
  listening_ = true;
  return true;
}

bool Rn2903Driver::stop_listening() {
  if (!listening_) return true;
  if (has_rxstop()) {
    const Rn2903Reply reply = command("radio rxstop");
    listening_ = false;
    return reply.kind == ReplyKind::ok;
  }
  // Below 1.0.5: wait for the watchdog's radio_err (or a frame) that ends the receive.
  const auto deadline =
      clock_.now() + std::chrono::milliseconds(effective_watchdog_ms()) + config_.reply_timeout;
  while (listening_) {
    const auto line = next_line(deadline);
    if (!line) {
      ++stats_.timeouts;
      listening_ = false;  // unknown: the failure count decides about a reset
      return false;
    }
    if (!line->empty() && !take_async(parse_rn2903_reply(*line))) ++stats_.unexpected_lines;
  }
  return true;
}

void Rn2903Driver::rearm() {
  // Below 1.0.5 a receive can only end by its watchdog, so listening here would delay the next
  // transmission by up to one watchdog period: there the next receive() arms it.
  if (!has_rxstop() || !ready_) return;
  if (!start_listening()) ++stats_.rearm_failures;
}

void Rn2903Driver::note_failure() {
  ++consecutive_failures_;
  if (consecutive_failures_ >= config_.max_consecutive_failures) recover();
}

bool Rn2903Driver::recover() {
  ++stats_.resets;
  try {
    start();
    return true;
  } catch (const Rn2903Error&) {
    // Still broken: stay not ready; the next call tries again.
    ready_ = false;
    consecutive_failures_ = 0;
    return false;
  }
}

namespace {

/// Lifts a hold its caller has on `clock` for its lifetime (see Rn2903Driver::send_held).
class LiftedHold {
 public:
  explicit LiftedHold(const Clock* clock) : clock_(clock) {
    if (clock_ != nullptr) clock_->release();
  }
  ~LiftedHold() {
    if (clock_ != nullptr) clock_->hold();
  }
  LiftedHold(const LiftedHold&) = delete;
  LiftedHold& operator=(const LiftedHold&) = delete;

 private:
  const Clock* clock_;
};

}  // namespace

bool Rn2903Driver::send_held(std::span<const std::uint8_t> frame, const Clock& clock) {
  return transmit(frame, &clock) == TxStatus::sent;
}

TxStatus Rn2903Driver::transmit(std::span<const std::uint8_t> payload) {
  return transmit(payload, nullptr);
}

TxStatus Rn2903Driver::transmit(std::span<const std::uint8_t> payload, const Clock* held) {
  if (payload.empty() || payload.size() > kMaxRadioPayload) return TxStatus::invalid_param;
  if (!ready_ && !recover()) return TxStatus::not_ready;
  auto fail = [&](TxStatus status) {
    ++stats_.tx_failures;
    note_failure();
    return status;
  };
  if (!ensure_paused() || !stop_listening()) return fail(TxStatus::busy);
  const Rn2903Reply first = command("radio tx " + to_hex(payload));
  switch (first.kind) {
    case ReplyKind::ok:
      break;
    case ReplyKind::busy:
      return fail(TxStatus::busy);
    case ReplyKind::invalid_param:
      return fail(TxStatus::invalid_param);
    case ReplyKind::malformed:
      return fail(TxStatus::timeout);
    default:
      ++stats_.unexpected_lines;
      return fail(TxStatus::radio_err);
  }
  transmitting_ = true;
  tx_result_.reset();
  const double airtime = airtime_ms(config_.lora, payload.size());
  const auto deadline = clock_.now() +
                        std::chrono::milliseconds(static_cast<int>(std::ceil(airtime))) +
                        config_.tx_margin;
  {
    // The frame's time on air is simulated time: the caller's hold is lifted meanwhile (the
    // module's radio_tx_ok holds the clock again, see Rn2903EmulatorHost).
    const LiftedHold on_air(held);
    while (transmitting_) {
      const auto line = next_line(deadline);
      if (!line) {
        transmitting_ = false;  // a radio_tx_ok after this is a stray line
        break;
      }
      if (!line->empty() && !take_async(parse_rn2903_reply(*line))) ++stats_.unexpected_lines;
    }
  }
  if (!tx_result_) {
    ++stats_.timeouts;
    return fail(TxStatus::timeout);
  }
  if (tx_result_ != TxStatus::sent) return fail(TxStatus::radio_err);
  ++stats_.frames_sent;
  consecutive_failures_ = 0;
  rearm();  // the answer to this frame may start within one turnaround
  return TxStatus::sent;
}

void Rn2903Driver::fill_signal(ReceivedFrame& frame) {
  if (frame.snr_db && frame.rssi_dbm) return;
  const Rn2903Reply snr = command("radio get snr");
  if (snr.kind == ReplyKind::number) frame.snr_db = static_cast<int>(snr.number);
  if (!has_rxstop()) return;  // no `radio get rssi` before 1.0.5
  const Rn2903Reply rssi = command("radio get rssi");
  if (rssi.kind == ReplyKind::number) frame.rssi_dbm = unwrap_rn2903_rssi(rssi.number);
}

std::optional<ReceivedFrame> Rn2903Driver::receive(std::chrono::milliseconds timeout) {
  const auto deadline = clock_.now() + timeout;
  if (!ready_ && !recover()) return std::nullopt;
  while (pending_.empty()) {
    if (!ensure_paused() || !start_listening()) {
      note_failure();
      return std::nullopt;
    }
    const auto line = next_line(deadline);
    if (!line) return std::nullopt;
    if (line->empty()) continue;
    const Rn2903Reply reply = parse_rn2903_reply(*line);
    if (take_async(reply)) {
      // A frame (kept), or the watchdog / a CRC error: listen again.
    } else {
      // A garbled radio_rx, or a line nobody asked for: the module is not listening any more
      // for sure only after rxstop, so stop and re-arm.
      ++stats_.unexpected_lines;
      stop_listening();
    }
  }
  ReceivedFrame frame = std::move(pending_.front());
  pending_.pop_front();
  consecutive_failures_ = 0;
  fill_signal(frame);
  rearm();  // the module left receive mode with this frame: the next one may follow at once
  return frame;
}

}  // namespace rb5::radio
