#include "radio/rn2903_driver.hpp"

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

Rn2903Driver::Rn2903Driver(SerialPort& port, Rn2903DriverConfig config)
    : port_(port), config_(std::move(config)) {
  if (auto error = config_.lora.validate(); !error.empty()) throw Rn2903Error(error);
}

void Rn2903Driver::send_line(const std::string& line) {
  const std::string framed = line + "\r\n";
  port_.write(std::span(reinterpret_cast<const std::uint8_t*>(framed.data()), framed.size()));
}

std::optional<std::string> Rn2903Driver::next_line(Clock::time_point deadline) {
  std::array<std::uint8_t, 600> buffer{};
  while (lines_.empty()) {
    const auto now = Clock::now();
    if (now >= deadline) return std::nullopt;
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
    const std::size_t n = port_.read_some(buffer, wait);
    for (auto& line :
         assembler_.feed(std::string_view(reinterpret_cast<const char*>(buffer.data()), n)))
      lines_.push_back(std::move(line));
  }
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

std::optional<Rn2903Reply> Rn2903Driver::next_reply(Clock::time_point deadline) {
  for (;;) {
    const auto line = next_line(deadline);
    if (!line) return std::nullopt;
    if (line->empty()) continue;
    Rn2903Reply reply = parse_rn2903_reply(*line);
    if (listening_ && reply.kind == ReplyKind::radio_rx) {
      // A frame that arrived while we were about to send something else.
      listening_ = false;
      ++stats_.frames_received;
      pending_.push_back(ReceivedFrame{std::move(reply.data), std::nullopt, std::nullopt});
      continue;
    }
    if (listening_ && reply.kind == ReplyKind::radio_err) {
      listening_ = false;  // the receive window or watchdog ran out
      continue;
    }
    return reply;
  }
}

Rn2903Reply Rn2903Driver::command(const std::string& line) {
  send_line(line);
  const auto reply = next_reply(Clock::now() + config_.reply_timeout);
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
                      (reply.text.empty() ? "" : " '" + reply.text + "'"));
}

void Rn2903Driver::start() {
  ready_ = false;
  listening_ = false;
  paused_ = false;
  lines_.clear();
  assembler_.clear();
  send_line("sys reset");
  // The module prints its version once it is back; anything before it is noise from before.
  const auto deadline = Clock::now() + config_.reset_timeout;
  for (;;) {
    const auto reply = next_reply(deadline);
    if (!reply)
      throw Rn2903Error("no version line within " + std::to_string(config_.reset_timeout.count()) +
                        " ms after 'sys reset' on " + port_.options().device +
                        " (is an RN2903 at 57600 baud there?)");
    if (reply->kind == ReplyKind::version) {
      version_ = reply->text;
      break;
    }
    if (reply->kind == ReplyKind::other && reply->text.rfind("RN", 0) == 0)
      throw Rn2903Error("module on " + port_.options().device + " is '" + reply->text +
                        "', not an RN2903 (US915)");
  }
  // The module takes commands again: confirm with `sys get ver`.
  const Rn2903Reply ver = command("sys get ver");
  if (ver.kind != ReplyKind::version)
    throw Rn2903Error("'sys get ver' answered " +
                      (ver.kind == ReplyKind::malformed ? ver.error : "'" + ver.text + "'") +
                      " after the reset");
  configure();
  ready_ = true;
  consecutive_failures_ = 0;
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
  expect_ok("radio set wdt " + std::to_string(config_.watchdog_ms));
}

bool Rn2903Driver::ensure_paused() {
  if (paused_ && Clock::now() < pause_renew_at_) return true;
  if (!stop_listening()) return false;
  const auto issued = Clock::now();
  const Rn2903Reply reply = command("mac pause");
  ++stats_.mac_pauses;
  // The reply is the pause in ms; 0 means the LoRaWAN stack could not be paused.
  if (reply.kind != ReplyKind::number || reply.number <= 0) {
    paused_ = false;
    return false;
  }
  paused_ = true;
  const double renew_ms = static_cast<double>(reply.number) * config_.pause_renew_fraction;
  // Cap so that a near-infinite pause does not overflow the clock.
  const auto renew = std::chrono::milliseconds(
      static_cast<std::int64_t>(std::min(renew_ms, 24.0 * 3600.0 * 1000.0)));
  pause_renew_at_ = issued + renew;
  return true;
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
  const Rn2903Reply reply = command("radio rxstop");
  listening_ = false;
  return reply.kind == ReplyKind::ok;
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

TxStatus Rn2903Driver::transmit(std::span<const std::uint8_t> payload) {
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
  const double airtime = airtime_ms(config_.lora, payload.size());
  const auto deadline = Clock::now() +
                        std::chrono::milliseconds(static_cast<int>(std::ceil(airtime))) +
                        config_.tx_margin;
  const auto second = next_reply(deadline);
  if (!second) {
    ++stats_.timeouts;
    return fail(TxStatus::timeout);
  }
  if (second->kind != ReplyKind::radio_tx_ok) return fail(TxStatus::radio_err);
  ++stats_.frames_sent;
  consecutive_failures_ = 0;
  return TxStatus::sent;
}

void Rn2903Driver::fill_signal(ReceivedFrame& frame) {
  if (frame.snr_db && frame.rssi_dbm) return;
  const Rn2903Reply snr = command("radio get snr");
  if (snr.kind == ReplyKind::number) frame.snr_db = static_cast<int>(snr.number);
  const Rn2903Reply rssi = command("radio get rssi");
  if (rssi.kind == ReplyKind::number) frame.rssi_dbm = static_cast<int>(rssi.number);
}

std::optional<ReceivedFrame> Rn2903Driver::receive(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  if (!ready_ && !recover()) return std::nullopt;
  while (pending_.empty()) {
    if (!ensure_paused() || !start_listening()) {
      note_failure();
      return std::nullopt;
    }
    const auto line = next_line(deadline);
    if (!line) return std::nullopt;
    if (line->empty()) continue;
    Rn2903Reply reply = parse_rn2903_reply(*line);
    if (reply.kind == ReplyKind::radio_rx) {
      listening_ = false;
      ++stats_.frames_received;
      pending_.push_back(ReceivedFrame{std::move(reply.data), std::nullopt, std::nullopt});
    } else if (reply.kind == ReplyKind::radio_err) {
      listening_ = false;  // watchdog: listen again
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
  return frame;
}

}  // namespace rb5::radio
