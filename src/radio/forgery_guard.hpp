// Bad-MIC frames: counted, rate-limited, and an alarm. A token bucket allows `burst` failed
// authentications at once and `refill_per_s` per second after that; with the bucket empty the
// link drops frames unverified (RejectReason::rate_limited), so a forger gets at most
// refill_per_s guesses a second whatever it sends: with a 4-byte MIC, one success in ~34 years
// at 4 per second. The alarm stays on for alarm_hold_s after the last bad MIC and travels in
// telemetry (Telemetry::forgery_alarm, uplink_bad_mic). Pure, no clock of its own.
//
// The price: while a forger keeps the bucket empty, genuine frames are dropped too (a denial of
// service an attacker on the channel can achieve anyway by jamming); in manual mode the robot
// then stops by its link timeout.
#pragma once

#include <cstdint>
#include <string>

namespace rb5::radio {

struct ForgeryGuardConfig {
  double burst = 16.0;         ///< failed authentications allowed at once, >= 1
  double refill_per_s = 4.0;   ///< sustained rate, > 0
  double alarm_hold_s = 10.0;  ///< alarm stays on this long after the last bad MIC, >= 0
};
/// Empty when the configuration is usable, else what is wrong.
std::string validate(const ForgeryGuardConfig& config);

class ForgeryGuard {
 public:
  /// Throws std::invalid_argument on a bad configuration.
  explicit ForgeryGuard(ForgeryGuardConfig config = {});
  /// May a frame arriving at now_s be verified? (False while the bucket is empty.)
  bool admit(double now_s);
  /// The frame admitted at now_s failed authentication.
  void bad_mic(double now_s);
  bool alarm(double now_s) const;
  std::uint64_t bad_mic_count() const { return bad_mic_count_; }
  std::uint64_t dropped_count() const { return dropped_count_; }

 private:
  void refill(double now_s);
  ForgeryGuardConfig config_;
  double tokens_;
  double last_s_ = 0.0;
  bool any_time_ = false;
  bool any_bad_ = false;
  double last_bad_s_ = 0.0;
  std::uint64_t bad_mic_count_ = 0;
  std::uint64_t dropped_count_ = 0;
};

}  // namespace rb5::radio
