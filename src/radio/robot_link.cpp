#include "radio/robot_link.hpp"

#include <algorithm>

namespace rb5::radio {

RobotLink::RobotLink(const Key128& key, RobotLinkConfig config, EstopLatchStore* latch_store)
    : config_(config),
      latch_store_(latch_store),
      opener_(key, config.robot_id, Direction::uplink),
      sealer_(key, config.robot_id, Direction::downlink),
      teleop_(config.teleop, config.boot),
      help_(config.help) {
  if (config_.lora) {
    scheduler_.emplace(*config_.lora);
    for (auto type : {MessageType::ack, MessageType::telemetry, MessageType::help_request})
      scheduler_->require_fits_dwell(frame_size(type), to_string(type));
  }
}

bool RobotLink::may_send(double now_s, MessageType type) const {
  return !scheduler_ || scheduler_->can_send(now_s * 1000.0, frame_size(type));
}

void RobotLink::sending(double now_s, MessageType type) {
  if (scheduler_) scheduler_->record(now_s * 1000.0, frame_size(type));
}

RobotLink::Incoming RobotLink::on_frame(std::span<const std::uint8_t> frame, double now_s,
                                        std::optional<int> rssi_dbm, std::optional<int> snr_db) {
  Incoming in{opener_.open(frame), std::nullopt};
  if (!in.result.frame) {
    ++stats_.rejected;
    if (in.result.reason == RejectReason::bad_mic) ++stats_.rejected_bad_mic;
    if (in.result.reason == RejectReason::replay || in.result.reason == RejectReason::too_old)
      ++stats_.rejected_replay;
    return in;
  }
  ++stats_.accepted;
  if (rssi_dbm) last_rssi_dbm_ = *rssi_dbm;
  if (snr_db) last_snr_db_ = *snr_db;
  const OpenedFrame& opened = *in.result.frame;
  if (const auto* ack = std::get_if<Ack>(&opened.message)) {
    if (auto report = help_.on_ack(*ack)) help_reports_.push_back(*report);
    teleop_.on_message(opened.message, now_s);  // still proof the link is alive
    return in;
  }
  const bool was_latched = teleop_.output().estop_latched;
  const AckStatus status = teleop_.on_message(opened.message, now_s);
  if (latch_store_ && teleop_.output().estop_latched != was_latched) {
    try {
      latch_store_->save(teleop_.output().estop_latched);
    } catch (const std::exception&) {
      ++stats_.latch_save_failures;  // the e-stop acts anyway; the adapter reports the count
    }
  }
  if (needs_ack(opened.header.type)) {
    auto ack = sealer_.seal(Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), status});
    if (ack && may_send(now_s, MessageType::ack)) {
      in.reply = std::move(ack);
      sending(now_s, MessageType::ack);
      ++stats_.acks_sent;
    } else if (ack) {
      pending_acks_.push_back(std::move(*ack));  // next_frame() sends it when allowed
    }
  }
  return in;
}

std::optional<std::vector<std::uint8_t>> RobotLink::next_frame(double now_s, Telemetry status) {
  for (auto& report : help_.take_failures()) help_reports_.push_back(std::move(report));
  if (!pending_acks_.empty()) {
    if (!may_send(now_s, MessageType::ack)) return std::nullopt;
    auto frame = std::move(pending_acks_.front());
    pending_acks_.erase(pending_acks_.begin());
    sending(now_s, MessageType::ack);
    ++stats_.acks_sent;
    return frame;
  }
  if (auto help = help_.due(now_s)) {
    if (!may_send(now_s, MessageType::help_request)) return std::nullopt;
    std::uint32_t counter = 0;
    auto frame = sealer_.seal(*help, &counter);
    if (frame) {
      help_.sent(counter, now_s);
      sending(now_s, MessageType::help_request);
    }
    return frame;
  }
  if (now_s < next_telemetry_s_ || !may_send(now_s, MessageType::telemetry)) return std::nullopt;
  sending(now_s, MessageType::telemetry);
  next_telemetry_s_ = now_s + config_.telemetry_interval_s;
  const TeleopOutput& out = teleop_.output();
  status.mode = out.mode;
  status.estop_latched = out.estop_latched;
  status.uplink_rssi_dbm = last_rssi_dbm_;
  status.uplink_snr_db = last_snr_db_;
  status.uplink_lost = static_cast<int>(std::min<std::uint64_t>(opener_.lost_frames(), 255));
  auto frame = sealer_.seal(status);
  if (frame) ++stats_.telemetry_sent;
  return frame;
}

std::vector<DeliveryReport> RobotLink::take_help_reports() {
  std::vector<DeliveryReport> out;
  out.swap(help_reports_);
  return out;
}

void RobotLink::restore_counters(const LinkCounters& saved) {
  sealer_.advance_counter_to(saved.tx_next);
  opener_.restore_window(saved.rx);
}

}  // namespace rb5::radio
