#include "radio/reliable_sender.hpp"

#include <algorithm>

namespace rb5::radio {

std::optional<Message> ReliableSender::due(double now_s) {
  if (current_ && current_->attempts > 0 && now_s >= current_->next_try_s &&
      (current_->attempts >= config_.max_attempts ||
       now_s - current_->first_sent_s >= config_.max_age_s)) {
    failures_.push_back({current_->message, false, AckStatus::accepted, current_->attempts});
    current_.reset();
  }
  if (!current_ && !queue_.empty()) {
    current_ = Outstanding{queue_.front(), 0, now_s, now_s, {}};
    queue_.pop_front();
  }
  if (current_ && now_s >= current_->next_try_s) return current_->message;
  return std::nullopt;
}

void ReliableSender::sent(std::uint32_t counter, double now_s) {
  if (!current_) return;
  if (current_->attempts == 0) current_->first_sent_s = now_s;
  ++current_->attempts;
  current_->next_try_s = now_s + config_.ack_timeout_s;
  current_->counters_low.push_back(static_cast<std::uint16_t>(counter & 0xFFFF));
}

std::optional<DeliveryReport> ReliableSender::on_ack(const Ack& ack) {
  if (!current_) return std::nullopt;
  const auto& c = current_->counters_low;
  if (std::find(c.begin(), c.end(), ack.acked_counter_low) == c.end()) return std::nullopt;
  DeliveryReport report{current_->message, true, ack.status, current_->attempts};
  current_.reset();
  return report;
}

std::vector<DeliveryReport> ReliableSender::take_failures() {
  std::vector<DeliveryReport> out;
  out.swap(failures_);
  return out;
}

}  // namespace rb5::radio
