// Stop-and-wait delivery of the messages that are acknowledged: one outstanding at a time, in
// order, retried after an ack timeout up to max_attempts. Every attempt is a new frame with a
// new counter (so the receiver's replay window stays strict); the receiver acts idempotently on
// a repeated mode change and acks every attempt. Pure: no I/O, time is a parameter.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "radio/messages.hpp"

namespace rb5::radio {

struct ReliableConfig {
  double ack_timeout_s = 0.3;
  int max_attempts = 16;
  /// Give up on a message this long after its first attempt, however many attempts remain: a
  /// mode change that could not get through before the robot's link timeout must not arrive
  /// later and override the hold the robot chose (the person decides again).
  double max_age_s = 1e9;
};

struct DeliveryReport {
  Message message;
  bool delivered = false;  ///< false: gave up after max_attempts
  AckStatus status = AckStatus::accepted;
  int attempts = 0;
};

class ReliableSender {
 public:
  explicit ReliableSender(ReliableConfig config = {}) : config_(config) {}
  void enqueue(const Message& message) { queue_.push_back(message); }
  /// The message to (re)send now, if any. Call sent() with the counter it went out with.
  std::optional<Message> due(double now_s);
  void sent(std::uint32_t counter, double now_s);
  /// An ack from the peer; returns the report when it completes the outstanding message.
  std::optional<DeliveryReport> on_ack(const Ack& ack);
  /// Reports of messages given up on (collected by due()).
  std::vector<DeliveryReport> take_failures();
  bool idle() const { return !current_ && queue_.empty(); }
  std::size_t queued() const { return queue_.size() + (current_ ? 1 : 0); }

 private:
  struct Outstanding {
    Message message;
    int attempts = 0;
    double next_try_s = 0.0;
    double first_sent_s = 0.0;
    std::vector<std::uint16_t> counters_low;  ///< of every attempt: an ack of any one counts
  };
  ReliableConfig config_;
  std::deque<Message> queue_;
  std::optional<Outstanding> current_;
  std::vector<DeliveryReport> failures_;
};

}  // namespace rb5::radio
