// The RN2903's replies as plain data, parsed from one line (without its "\r\n"). Pure: no I/O,
// fuzzed by fuzz_rn2903_reply. Command reference: Microchip DS40001811 (RN2903 LoRa Technology
// Module Command Reference User's Guide), sections "sys", "mac pause" and "radio".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rb5::radio {

enum class ReplyKind {
  ok,             ///< "ok"
  invalid_param,  ///< "invalid_param"
  busy,           ///< "busy"
  radio_tx_ok,    ///< "radio_tx_ok" (second reply of radio tx)
  radio_rx,       ///< "radio_rx  <hex>" (second reply of radio rx)
  radio_err,      ///< "radio_err" (tx failed, rx window/watchdog ran out)
  number,         ///< a decimal integer: mac pause (ms), radio get snr / rssi
  version,        ///< "RN2903 1.0.5 Nov 06 2018 10:45:27" (sys reset, sys get ver)
  other,          ///< any other printable text (e.g. "on", "lora", "4/5")
  malformed,      ///< not a valid reply: see error
};

struct Rn2903Reply {
  ReplyKind kind = ReplyKind::malformed;
  std::vector<std::uint8_t> data;  ///< radio_rx payload
  std::int64_t number = 0;         ///< number replies
  std::string text;                ///< version / other
  std::string error;               ///< malformed: what is wrong
};

/// Largest LoRa payload the RN2903 sends or receives.
inline constexpr std::size_t kMaxRadioPayload = 255;

Rn2903Reply parse_rn2903_reply(std::string_view line);
const char* to_string(ReplyKind kind);

/// Splits the UART byte stream into lines at "\r\n" (a bare '\n' also ends a line, a '\r'
/// alone is dropped). A line longer than `max_line` is discarded whole and counted.
class LineAssembler {
 public:
  explicit LineAssembler(std::size_t max_line = 600) : max_line_(max_line) {}
  /// Feeds bytes; returns the lines completed by them.
  std::vector<std::string> feed(std::string_view bytes);
  std::size_t overlong_lines() const { return overlong_; }
  void clear() {
    partial_.clear();
    discarding_ = false;
  }

 private:
  std::size_t max_line_;
  std::string partial_;
  bool discarding_ = false;
  std::size_t overlong_ = 0;
};

}  // namespace rb5::radio
