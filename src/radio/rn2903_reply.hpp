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

/// Parses one line. Bytes before "RN2" are dropped first: the module may print a non-printable
/// byte (UART noise at power-up) before its version banner.
Rn2903Reply parse_rn2903_reply(std::string_view line);
const char* to_string(ReplyKind kind);

/// A version banner taken apart: "RN2903 1.0.5 Nov 06 2018 10:45:27" (US915, Microchip's
/// RN2903NA firmware), "RN2903 SA1.0.3 ..." (RN2903SA), "RN2903 AS923 1.0.6 ..." (AS923 band
/// plan). The strings are HW_STR and VER_STR in the firmware's parser/parser.c.
struct Rn2903Version {
  std::string model;  ///< "RN2903" (or another module, e.g. "RN2483")
  std::string band;   ///< "" for the North American (US915) firmware, else "AS923", "SA", ...
  int major = 0, minor = 0, patch = 0;
  bool at_least(int ma, int mi, int pa) const {
    if (major != ma) return major > ma;
    if (minor != mi) return minor > mi;
    return patch >= pa;
  }
  /// "1.0.5"
  std::string number_text() const;
};

/// nullopt when `banner` has no "<model> [band] [prefix]x.y.z" at its start.
std::optional<Rn2903Version> parse_rn2903_version(std::string_view banner);

/// `radio get rssi` prints an int8 (RADIO_GetPacketRSSI in radio_driver_SX1276.c) of a value
/// that reaches -189 dBm, so weak frames below -128 dBm wrap to positive numbers. No received
/// frame is above 0 dBm: a positive reply is unwrapped (minus 256).
inline int unwrap_rn2903_rssi(std::int64_t reply) {
  return static_cast<int>(reply > 0 ? reply - 256 : reply);
}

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
