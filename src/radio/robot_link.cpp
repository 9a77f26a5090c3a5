#include "radio/robot_link.hpp"

#include <algorithm>
#include <stdexcept>

namespace rb5::radio {

RobotLink::RobotLink(const Key128& root_key, RobotLinkConfig config, EstopLatchStore* latch_store,
                     NonceSource nonces)
    : root_key_(root_key),
      join_key_(derive_join_key(root_key, config.robot_id)),
      config_(config),
      mic_bytes_(effective_mic_bytes(config.security, config.lora.has_value())),
      latch_store_(latch_store),
      nonces_(std::move(nonces)),
      guard_(config.security.forgery),
      teleop_(config.teleop, config.boot),
      help_(config.help) {
  if (auto error = validate(config_.security); !error.empty())
    throw std::invalid_argument("robot link: " + error);
  if (!nonces_) throw std::invalid_argument("robot link: no nonce source");
  if (config_.quiet_after_telemetry < 1 || config_.quiet_after_telemetry > 100)
    throw std::invalid_argument("robot link: quiet_after_telemetry must be in [1, 100]");
  if (config_.lora) {
    scheduler_.emplace(*config_.lora);
    // Heard more often than this, the base station is streaming drive frames (and a little
    // slack, for one frame lost).
    base_stream_gap_s_ =
        1.5 * lora_link_timing(config_.lora->params, config_.lora->policy).drive_interval_s;
    for (auto type : {MessageType::ack, MessageType::telemetry, MessageType::help_request,
                      MessageType::join_request})
      scheduler_->require_fits_dwell(frame_size(type, mic_bytes_), to_string(type));
  }
  start_join();
}

bool RobotLink::in_turn(double now_s) const {
  if (!scheduler_) return true;  // Wi-Fi: full duplex
  const double since_s = now_s - last_heard_s_;
  // The base station leaves the robot a turn after each of its frames (BaseLink::sending): while
  // it is heard at least every drive interval (a joystick streams), the robot's own frames go in
  // that turn, within one turnaround of the frame heard, not into the base station's next one.
  const double turnaround_s = config_.lora->policy.turnaround_ms / 1000.0;
  return since_s <= turnaround_s || since_s > base_stream_gap_s_;
}

bool RobotLink::may_send(double now_s, MessageType type) const {
  return !scheduler_ || scheduler_->can_send(now_s * 1000.0, frame_size(type, mic_bytes_));
}

void RobotLink::sending(double now_s, MessageType type) {
  if (!scheduler_) return;
  const auto answer = answer_type(type);
  scheduler_->record(now_s * 1000.0, frame_size(type, mic_bytes_),
                     answer ? frame_size(*answer, mic_bytes_) : 0);
}

void RobotLink::start_join() {
  // The current session (if any) keeps working until a join accept for this nonce arrives, so
  // a forged or replayed trigger costs a join request, never the link.
  if (join_nonce_) return;
  join_nonce_ = nonces_();
  if (jitter_state_ == 0) jitter_state_ = *join_nonce_ | 1;  // xorshift64 seed, never 0
  next_join_s_ = -1e300;
}

std::optional<std::vector<std::uint8_t>> RobotLink::seal(const Message& message,
                                                         std::uint32_t* counter) {
  if (!session_) return std::nullopt;
  auto frame = session_->sealer.seal(message, counter);
  if (!frame) start_join();  // counter exhausted: a new session restarts it at 0
  return frame;
}

RobotLink::Incoming RobotLink::reject(std::span<const std::uint8_t>, RejectReason reason,
                                      std::string error, double now_s) {
  ++stats_.rejected;
  switch (reason) {
    case RejectReason::bad_mic:
      ++stats_.rejected_bad_mic;
      guard_.bad_mic(now_s);
      break;
    case RejectReason::replay:
    case RejectReason::too_old:
      ++stats_.rejected_replay;
      break;
    case RejectReason::rate_limited:
      ++stats_.rejected_rate_limited;
      break;
    case RejectReason::counter_jump:
      ++stats_.rejected_counter_jump;
      start_join();  // only the base station can seal it: resynchronise with a new session
      break;
    default:
      break;
  }
  return {OpenResult{std::nullopt, reason, std::move(error)}, std::nullopt};
}

RobotLink::Incoming RobotLink::on_join_frame(std::span<const std::uint8_t> frame,
                                             const FrameHeader& header, double now_s) {
  if (header.direction != Direction::uplink)
    return reject(frame, RejectReason::wrong_direction,
                  "a join request travels to the base station, not to the robot", now_s);
  if (header.robot_id != config_.robot_id)
    return reject(frame, RejectReason::wrong_robot,
                  "join frame is for robot " + std::to_string(header.robot_id), now_s);
  if (header.type == MessageType::join_accept && !join_nonce_)
    return reject(frame, RejectReason::stale_join, "join accept while no join is in progress",
                  now_s);
  const JoinOpenResult opened = open_join_frame(join_key_, config_.robot_id, Direction::uplink,
                                                frame, join_nonce_.value_or(0), mic_bytes_);
  if (!opened.message)
    return reject(frame, RejectReason::bad_mic, opened.error, now_s);  // includes old accepts
  ++stats_.accepted;
  unanswered_telemetry_ = 0;
  Incoming in{OpenResult{OpenedFrame{header, 0, *opened.message}, RejectReason::malformed, {}},
              std::nullopt};
  if (const auto* accept = std::get_if<JoinAccept>(&*opened.message)) {
    const Key128 key =
        derive_session_key(root_key_, config_.robot_id, *join_nonce_, accept->base_nonce);
    session_.emplace(
        Session{FrameOpener(key, config_.robot_id, Direction::uplink, mic_bytes_,
                            config_.security.max_counter_gap),
                FrameSealer(key, config_.robot_id, Direction::downlink, 0, mic_bytes_)});
    join_nonce_.reset();
    pending_acks_.clear();      // sealed in the old session
    next_telemetry_s_ = now_s;  // the first frame of the session confirms it to the base station
    ++stats_.sessions;
  } else if (now_s >= earliest_rejoin_s_) {  // Rejoin: the base station has no session
    earliest_rejoin_s_ = now_s + config_.security.join_interval_s;
    start_join();
    next_join_s_ = now_s;  // answer at once: the base station has just finished sending and listens
  }
  return in;
}

void RobotLink::on_latch_change(bool was_latched) {
  if (!latch_store_ || teleop_.output().estop_latched == was_latched) return;
  try {
    latch_store_->save(teleop_.output().estop_latched);
  } catch (const std::exception&) {
    ++stats_.latch_save_failures;  // the e-stop acts anyway; the adapter reports the count
  }
}

RobotLink::Incoming RobotLink::on_frame(std::span<const std::uint8_t> frame, double now_s,
                                        std::optional<int> rssi_dbm, std::optional<int> snr_db) {
  if (scheduler_) scheduler_->heard();  // the base station's frame has ended: the channel is free
  last_heard_s_ = now_s;
  if (!guard_.admit(now_s))
    return reject(frame, RejectReason::rate_limited,
                  "dropped unverified: too many frames failed authentication recently", now_s);
  const HeaderResult parsed = parse_frame_header(frame, mic_bytes_);
  if (parsed.header && is_join_type(parsed.header->type))
    return on_join_frame(frame, *parsed.header, now_s);
  if (!session_)
    return reject(frame, RejectReason::no_session, "no session yet: the robot is joining", now_s);
  Incoming in{session_->opener.open(frame), std::nullopt};
  if (!in.result.frame) return reject(frame, in.result.reason, in.result.error, now_s);
  ++stats_.accepted;
  unanswered_telemetry_ = 0;
  if (rssi_dbm) last_rssi_dbm_ = *rssi_dbm;
  if (snr_db) last_snr_db_ = *snr_db;
  const OpenedFrame& opened = *in.result.frame;
  if (const auto* ack = std::get_if<Ack>(&opened.message)) {
    if (auto report = help_.on_ack(*ack)) {
      help_reports_.push_back(*report);
    } else if (last_telemetry_counter_low_ &&
               ack->acked_counter_low == *last_telemetry_counter_low_) {
      ++stats_.telemetry_acks_heard;  // the base station answers telemetry: quiet() can tell
    }
    teleop_.on_message(opened.message, now_s);  // still proof the link is alive
    return in;
  }
  const bool was_latched = teleop_.output().estop_latched;
  const AckStatus status = teleop_.on_message(opened.message, now_s);
  on_latch_change(was_latched);
  if (needs_ack(opened.header.type)) {
    auto ack = seal(Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), status});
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

std::optional<std::vector<std::uint8_t>> RobotLink::map_frame(double now_s,
                                                              const Message& message) {
  const MessageType type = message_type(message);
  if (type != MessageType::map_tile && type != MessageType::path_preview) return std::nullopt;
  if (!session_ || !validate_message(message).empty() || !may_send(now_s, type))
    return std::nullopt;
  auto frame = seal(message);
  if (frame) sending(now_s, type);
  return frame;
}

std::optional<std::vector<std::uint8_t>> RobotLink::next_frame(double now_s, Telemetry status) {
  for (auto& report : help_.take_failures()) help_reports_.push_back(std::move(report));
  if (join_nonce_ && now_s >= next_join_s_ && may_send(now_s, MessageType::join_request)) {
    // Retry after 0.5..1.5 join intervals: a fixed period could stay in step with the base
    // station's rejoin requests, and two half-duplex radios sending together never hear each other.
    jitter_state_ ^= jitter_state_ << 13;
    jitter_state_ ^= jitter_state_ >> 7;
    jitter_state_ ^= jitter_state_ << 17;
    const double spread = 0.5 + static_cast<double>(jitter_state_ % 1024) / 1024.0;
    next_join_s_ = now_s + config_.security.join_interval_s * spread;
    sending(now_s, MessageType::join_request);
    ++stats_.join_requests_sent;
    return seal_join_frame(join_key_, config_.robot_id, JoinRequest{*join_nonce_}, 0, mic_bytes_);
  }
  if (!session_) return std::nullopt;
  if (!pending_acks_.empty()) {
    if (!may_send(now_s, MessageType::ack)) return std::nullopt;
    auto frame = std::move(pending_acks_.front());
    pending_acks_.erase(pending_acks_.begin());
    sending(now_s, MessageType::ack);
    ++stats_.acks_sent;
    return frame;
  }
  if (auto help = help_.due(now_s)) {
    if (!may_send(now_s, MessageType::help_request) || !in_turn(now_s)) return std::nullopt;
    std::uint32_t counter = 0;
    auto frame = seal(*help, &counter);
    if (frame) {
      help_.sent(counter, now_s);
      sending(now_s, MessageType::help_request);
    }
    return frame;
  }
  if (now_s < next_telemetry_s_ || !may_send(now_s, MessageType::telemetry) || !in_turn(now_s))
    return std::nullopt;
  sending(now_s, MessageType::telemetry);
  next_telemetry_s_ = now_s + config_.telemetry_interval_s;
  const TeleopOutput& out = teleop_.output();
  status.mode = out.mode;
  status.estop_latched = out.estop_latched;
  status.uplink_rssi_dbm = last_rssi_dbm_;
  status.uplink_snr_db = last_snr_db_;
  status.uplink_lost =
      static_cast<int>(std::min<std::uint64_t>(session_->opener.lost_frames(), 255));
  status.forgery_alarm = guard_.alarm(now_s);
  status.uplink_bad_mic = static_cast<int>(std::min<std::uint64_t>(guard_.bad_mic_count(), 255));
  std::uint32_t counter = 0;
  auto frame = seal(status, &counter);
  if (frame) {
    ++stats_.telemetry_sent;
    ++unanswered_telemetry_;
    last_telemetry_counter_low_ = static_cast<std::uint16_t>(counter & 0xFFFF);
  }
  return frame;
}

std::vector<DeliveryReport> RobotLink::take_help_reports() {
  std::vector<DeliveryReport> out;
  out.swap(help_reports_);
  return out;
}

}  // namespace rb5::radio
