#include "radio/forgery_guard.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rb5::radio {

std::string validate(const ForgeryGuardConfig& c) {
  if (!(c.burst >= 1.0) || !std::isfinite(c.burst)) return "forgery guard burst must be >= 1";
  if (!(c.refill_per_s > 0.0) || !std::isfinite(c.refill_per_s))
    return "forgery guard refill_per_s must be > 0";
  if (!(c.alarm_hold_s >= 0.0) || !std::isfinite(c.alarm_hold_s))
    return "forgery guard alarm_hold_s must be >= 0";
  return {};
}

ForgeryGuard::ForgeryGuard(ForgeryGuardConfig config) : config_(config), tokens_(config.burst) {
  if (auto error = validate(config_); !error.empty()) throw std::invalid_argument(error);
}

void ForgeryGuard::refill(double now_s) {
  if (!std::isfinite(now_s)) return;  // no credit for a broken clock
  if (any_time_ && now_s > last_s_)
    tokens_ = std::min(config_.burst, tokens_ + (now_s - last_s_) * config_.refill_per_s);
  if (!any_time_ || now_s > last_s_) last_s_ = now_s;  // a step back earns nothing
  any_time_ = true;
}

bool ForgeryGuard::admit(double now_s) {
  refill(now_s);
  if (tokens_ >= 1.0) return true;
  ++dropped_count_;
  return false;
}

void ForgeryGuard::bad_mic(double now_s) {
  tokens_ = std::max(0.0, tokens_ - 1.0);
  ++bad_mic_count_;
  any_bad_ = true;
  if (std::isfinite(now_s)) last_bad_s_ = std::max(last_bad_s_, now_s);
}

bool ForgeryGuard::alarm(double now_s) const {
  return any_bad_ && !(now_s - last_bad_s_ > config_.alarm_hold_s);
}

}  // namespace rb5::radio
