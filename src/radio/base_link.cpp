#include "radio/base_link.hpp"

namespace rb5::radio {

BaseLink::BaseLink(const Key128& key, BaseLinkConfig config)
    : config_(config),
      opener_(key, config.robot_id, Direction::downlink),
      sealer_(key, config.robot_id, Direction::uplink),
      commands_(ReliableConfig{config.timing.ack_timeout_s, config.max_attempts,
                               config.command_lifetime_s}) {
  if (config_.lora) {
    scheduler_.emplace(*config_.lora);
    for (auto type : {MessageType::drive, MessageType::mode, MessageType::position,
                      MessageType::hand_back, MessageType::estop_release, MessageType::ack})
      scheduler_->require_fits_dwell(frame_size(type), to_string(type));
  }
}

bool BaseLink::may_send(double now_s, MessageType type) const {
  return !scheduler_ || scheduler_->can_send(now_s * 1000.0, frame_size(type));
}

void BaseLink::sending(double now_s, MessageType type) {
  if (scheduler_) scheduler_->record(now_s * 1000.0, frame_size(type));
}

std::optional<std::vector<std::uint8_t>> BaseLink::next_frame(double now_s) {
  for (auto& failure : commands_.take_failures()) reports_.push_back(std::move(failure));
  // Acks first (the robot waits for them), then commands, then the joystick. Nothing is sealed
  // before the duty cycle allows it, so no counter is burnt on a frame that waits.
  if (!pending_acks_.empty()) {
    if (!may_send(now_s, MessageType::ack)) return std::nullopt;
    auto frame = std::move(pending_acks_.front());
    pending_acks_.erase(pending_acks_.begin());
    sending(now_s, MessageType::ack);
    return frame;
  }
  if (auto command = commands_.due(now_s)) {
    const MessageType type = message_type(*command);
    if (!may_send(now_s, type)) return std::nullopt;
    std::uint32_t counter = 0;
    auto frame = sealer_.seal(*command, &counter);
    if (frame) {
      commands_.sent(counter, now_s);
      sending(now_s, type);
    }
    return frame;
  }
  for (auto& failure : commands_.take_failures()) reports_.push_back(std::move(failure));
  if (joystick_ && now_s >= next_drive_s_ && may_send(now_s, MessageType::drive)) {
    next_drive_s_ = now_s + config_.timing.drive_interval_s;
    auto frame = sealer_.seal(*joystick_);
    if (frame) {
      ++drive_frames_sent_;
      sending(now_s, MessageType::drive);
    }
    return frame;
  }
  return std::nullopt;
}

BaseLink::Incoming BaseLink::on_frame(std::span<const std::uint8_t> frame, double now_s) {
  Incoming in{opener_.open(frame), std::nullopt};
  if (!in.result.frame) return in;
  const OpenedFrame& opened = *in.result.frame;
  if (const auto* ack = std::get_if<Ack>(&opened.message)) {
    if (auto report = commands_.on_ack(*ack)) reports_.push_back(*report);
  } else if (const auto* t = std::get_if<Telemetry>(&opened.message)) {
    telemetry_ = *t;
  } else if (const auto* help = std::get_if<HelpRequest>(&opened.message)) {
    help_.push_back(*help);
    auto reply =
        sealer_.seal(Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), AckStatus::accepted});
    if (reply && may_send(now_s, MessageType::ack)) {
      in.reply = std::move(reply);
      sending(now_s, MessageType::ack);
    } else if (reply) {
      pending_acks_.push_back(std::move(*reply));  // next_frame() sends it when allowed
    }
  }
  return in;
}

std::vector<DeliveryReport> BaseLink::take_reports() {
  std::vector<DeliveryReport> out;
  out.swap(reports_);
  return out;
}

std::vector<HelpRequest> BaseLink::take_help_requests() {
  std::vector<HelpRequest> out;
  out.swap(help_);
  return out;
}

void BaseLink::restore_counters(const LinkCounters& saved) {
  sealer_.advance_counter_to(saved.tx_next);
  opener_.restore_window(saved.rx);
}

}  // namespace rb5::radio
