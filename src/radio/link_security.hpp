// Settings both ends of the link share: MIC length, counter gap, join retry, forgery guard.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "radio/forgery_guard.hpp"
#include "radio/frame.hpp"

namespace rb5::radio {

struct LinkSecurityConfig {
  /// MIC bytes 4..16; nullopt: 4 with LoRa (lora set), 8 without (UDP). Both ends must agree.
  std::optional<std::size_t> mic_bytes;
  /// See kDefaultMaxCounterGap; 1..2^31.
  std::uint32_t max_counter_gap = kDefaultMaxCounterGap;
  /// Robot: join request retry; base station: rejoin request while it has no session. > 0 s.
  double join_interval_s = 1.0;
  /// Base station: a join it answered but the robot never confirmed is dropped after this long
  /// (> the robot's duty-cycle wait after its join request). > 0 s.
  double join_timeout_s = 30.0;
  ForgeryGuardConfig forgery;
};

/// The MIC length in force.
inline std::size_t effective_mic_bytes(const LinkSecurityConfig& c, bool lora) {
  return c.mic_bytes.value_or(lora ? kLoraMicBytes : kUdpMicBytes);
}

/// Empty when usable, else what is wrong (checked by the links' constructors).
inline std::string validate(const LinkSecurityConfig& c) {
  if (c.mic_bytes) {
    if (auto e = validate_mic_bytes(*c.mic_bytes); !e.empty()) return e;
  }
  if (c.max_counter_gap < 1 || c.max_counter_gap > 0x80000000u)
    return "max_counter_gap " + std::to_string(c.max_counter_gap) + " is outside 1..2^31";
  if (!(c.join_interval_s > 0.0) || c.join_interval_s > 1e6) return "join_interval_s must be > 0 s";
  return validate(c.forgery);
}

}  // namespace rb5::radio
