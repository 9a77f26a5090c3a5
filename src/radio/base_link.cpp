#include "radio/base_link.hpp"

namespace rb5::radio {

BaseLink::BaseLink(const Key128& key, BaseLinkConfig config)
    : config_(config),
      opener_(key, config.robot_id, Direction::downlink),
      sealer_(key, config.robot_id, Direction::uplink),
      commands_(ReliableConfig{config.timing.ack_timeout_s, config.max_attempts,
                               config.command_lifetime_s}) {}

std::optional<std::vector<std::uint8_t>> BaseLink::next_frame(double now_s) {
  for (auto& failure : commands_.take_failures()) reports_.push_back(std::move(failure));
  if (auto command = commands_.due(now_s)) {
    std::uint32_t counter = 0;
    auto frame = sealer_.seal(*command, &counter);
    if (frame) commands_.sent(counter, now_s);
    return frame;
  }
  for (auto& failure : commands_.take_failures()) reports_.push_back(std::move(failure));
  if (joystick_ && now_s >= next_drive_s_) {
    next_drive_s_ = now_s + config_.timing.drive_interval_s;
    auto frame = sealer_.seal(*joystick_);
    if (frame) ++drive_frames_sent_;
    return frame;
  }
  return std::nullopt;
}

BaseLink::Incoming BaseLink::on_frame(std::span<const std::uint8_t> frame, double /*now_s*/) {
  Incoming in{opener_.open(frame), std::nullopt};
  if (!in.result.frame) return in;
  const OpenedFrame& opened = *in.result.frame;
  if (const auto* ack = std::get_if<Ack>(&opened.message)) {
    if (auto report = commands_.on_ack(*ack)) reports_.push_back(*report);
  } else if (const auto* t = std::get_if<Telemetry>(&opened.message)) {
    telemetry_ = *t;
  } else if (const auto* help = std::get_if<HelpRequest>(&opened.message)) {
    help_.push_back(*help);
    in.reply =
        sealer_.seal(Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), AckStatus::accepted});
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

}  // namespace rb5::radio
