#include "radio/base_link.hpp"

#include <stdexcept>

namespace rb5::radio {
namespace {

/// Rejoin requests go 1.5 join intervals apart: out of step with the robot's join retries.
constexpr double kRejoinIntervalFactor = 1.5;

}  // namespace

BaseLink::BaseLink(const Key128& root_key, BaseLinkConfig config, NonceSource nonces)
    : root_key_(root_key),
      join_key_(derive_join_key(root_key, config.robot_id)),
      config_(config),
      mic_bytes_(effective_mic_bytes(config.security, config.lora.has_value())),
      nonces_(std::move(nonces)),
      guard_(config.security.forgery),
      commands_(ReliableConfig{config.timing.ack_timeout_s, config.max_attempts,
                               config.command_lifetime_s}) {
  if (auto error = validate(config_.security); !error.empty())
    throw std::invalid_argument("base link: " + error);
  if (!nonces_) throw std::invalid_argument("base link: no nonce source");
  if (config_.lora) {
    scheduler_.emplace(*config_.lora);
    for (auto type : {MessageType::drive, MessageType::mode, MessageType::position,
                      MessageType::hand_back, MessageType::estop_release, MessageType::ack,
                      MessageType::join_accept, MessageType::rejoin})
      scheduler_->require_fits_dwell(frame_size(type, mic_bytes_), to_string(type));
  }
}

bool BaseLink::may_send(double now_s, MessageType type) const {
  return !scheduler_ || scheduler_->can_send(now_s * 1000.0, frame_size(type, mic_bytes_));
}

void BaseLink::sending(double now_s, MessageType type) {
  if (!scheduler_) return;
  // After every frame the robot has its turn (half duplex): the answer to it, or the robot's
  // own frames, which it sends right after hearing one of ours (RobotLink::in_turn); telemetry
  // is the longest of them.
  (void)answer_type(type);
  scheduler_->record(now_s * 1000.0, frame_size(type, mic_bytes_),
                     frame_size(MessageType::telemetry, mic_bytes_));
}

void BaseLink::queue_reply(Incoming& in, std::vector<std::uint8_t> frame, MessageType type,
                           double now_s) {
  if (may_send(now_s, type)) {
    in.reply = std::move(frame);
    sending(now_s, type);
  } else {
    pending_acks_.push_back(std::move(frame));  // next_frame() sends it when allowed
  }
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
  // A join answered but never confirmed (a replayed request, or the robot went away) expires,
  // so that it cannot block the rejoin requests of a base station without a session.
  if (pending_ && now_s - pending_since_s_ > config_.security.join_timeout_s) pending_.reset();
  // No rejoin request while a join waits for the robot's first frame: the robot would start yet
  // another join, and frames sealed meanwhile would miss it.
  if (((!current_ && !pending_) || rejoin_wanted_) && now_s >= next_rejoin_s_ &&
      may_send(now_s, MessageType::rejoin)) {
    next_rejoin_s_ = now_s + kRejoinIntervalFactor * config_.security.join_interval_s;
    rejoin_wanted_ = false;
    sending(now_s, MessageType::rejoin);
    ++stats_.rejoins_sent;
    return seal_join_frame(join_key_, config_.robot_id, Rejoin{}, 0, mic_bytes_);
  }
  // Commands wait for a session. Without a confirmed one, the join just answered is the robot's
  // (its ack will confirm it).
  Session* session = current_ ? &*current_ : pending_ ? &*pending_ : nullptr;
  if (!session) return std::nullopt;
  FrameSealer& sealer = session->sealer;
  if (auto command = commands_.due(now_s)) {
    const MessageType type = message_type(*command);
    if (!may_send(now_s, type)) return std::nullopt;
    std::uint32_t counter = 0;
    auto frame = sealer.seal(*command, &counter);
    if (frame) {
      commands_.sent(counter, now_s);
      sending(now_s, type);
    } else {
      rejoin_wanted_ = true;  // counter exhausted
    }
    return frame;
  }
  for (auto& failure : commands_.take_failures()) reports_.push_back(std::move(failure));
  if (joystick_ && now_s >= next_drive_s_ && may_send(now_s, MessageType::drive)) {
    next_drive_s_ = now_s + config_.timing.drive_interval_s;
    auto frame = sealer.seal(*joystick_);
    if (frame) {
      ++drive_frames_sent_;
      sending(now_s, MessageType::drive);
    } else {
      rejoin_wanted_ = true;
    }
    return frame;
  }
  return std::nullopt;
}

BaseLink::Incoming BaseLink::reject(RejectReason reason, std::string error, double now_s) {
  ++stats_.rejected;
  if (reason == RejectReason::bad_mic) {
    ++stats_.rejected_bad_mic;
    guard_.bad_mic(now_s);
    // Without a confirmed session this may be the robot talking in one we lost (we restarted,
    // and a replayed join request holds pending_): ask it to join. A forger gains nothing by it.
    if (!current_) rejoin_wanted_ = true;
  }
  if (reason == RejectReason::rate_limited) ++stats_.rejected_rate_limited;
  if (reason == RejectReason::counter_jump) rejoin_wanted_ = true;
  return {OpenResult{std::nullopt, reason, std::move(error)}, std::nullopt};
}

BaseLink::Incoming BaseLink::on_join_request(std::span<const std::uint8_t> frame, double now_s) {
  const JoinOpenResult opened =
      open_join_frame(join_key_, config_.robot_id, Direction::downlink, frame, 0, mic_bytes_);
  if (!opened.message) return reject(RejectReason::bad_mic, opened.error, now_s);
  const auto* request = std::get_if<JoinRequest>(&*opened.message);
  if (!request)
    return reject(RejectReason::wrong_direction, "only join requests travel down", now_s);
  ++stats_.accepted;
  FrameHeader header{Direction::downlink, MessageType::join_request, config_.robot_id, 0};
  Incoming in{OpenResult{OpenedFrame{header, 0, *opened.message}, RejectReason::malformed, {}},
              std::nullopt};
  if (current_ && current_->robot_nonce == request->robot_nonce)
    return in;  // a replay of the request that opened the working session
  if (!pending_ || pending_->robot_nonce != request->robot_nonce) {
    const std::uint64_t base_nonce = nonces_();
    const Key128 key =
        derive_session_key(root_key_, config_.robot_id, request->robot_nonce, base_nonce);
    pending_.emplace(Session{request->robot_nonce,
                             FrameOpener(key, config_.robot_id, Direction::downlink, mic_bytes_,
                                         config_.security.max_counter_gap),
                             FrameSealer(key, config_.robot_id, Direction::uplink, 0, mic_bytes_),
                             seal_join_frame(join_key_, config_.robot_id, JoinAccept{base_nonce},
                                             request->robot_nonce, mic_bytes_)});
    pending_since_s_ = now_s;  // a repeated request does not extend it
  }
  ++stats_.join_accepts_sent;
  queue_reply(in, pending_->accept, MessageType::join_accept, now_s);
  return in;
}

BaseLink::Incoming BaseLink::on_frame(std::span<const std::uint8_t> frame, double now_s) {
  if (scheduler_) scheduler_->heard();  // the robot's frame has ended: the channel is free
  if (!guard_.admit(now_s))
    return reject(RejectReason::rate_limited,
                  "dropped unverified: too many frames failed authentication recently", now_s);
  const HeaderResult parsed = parse_frame_header(frame, mic_bytes_);
  if (parsed.header && is_join_type(parsed.header->type)) {
    if (parsed.header->direction != Direction::downlink ||
        parsed.header->robot_id != config_.robot_id)
      return reject(RejectReason::wrong_direction,
                    "join frame for another robot or sent by a base station", now_s);
    return on_join_request(frame, now_s);
  }
  if (!current_ && !pending_)
    return reject(RejectReason::no_session, "no session: waiting for the robot's join", now_s);
  OpenResult result = current_ ? current_->opener.open(frame) : OpenResult{};
  if (!result.frame && pending_ && (!current_ || result.reason == RejectReason::bad_mic)) {
    OpenResult in_pending = pending_->opener.open(frame);
    if (in_pending.frame) {
      // The robot's first frame under the new key: it has the session, the old one is over.
      current_ = std::move(pending_);
      pending_.reset();
      pending_acks_.clear();
      ++stats_.sessions;
      result = std::move(in_pending);
    } else if (!current_) {
      result = std::move(in_pending);
    }
  }
  if (!result.frame) return reject(result.reason, result.error, now_s);
  ++stats_.accepted;
  Incoming in{std::move(result), std::nullopt};
  const OpenedFrame& opened = *in.result.frame;
  if (const auto* ack = std::get_if<Ack>(&opened.message)) {
    if (auto report = commands_.on_ack(*ack)) reports_.push_back(*report);
  } else if (const auto* t = std::get_if<Telemetry>(&opened.message)) {
    telemetry_ = *t;
    // The robot's keep-alive: only when nothing else is due (a command or the joystick's frames
    // show the link anyway) and the air is free now (a late answer is not worth a queue).
    if (config_.ack_telemetry && commands_.idle() && !joystick_ &&
        may_send(now_s, MessageType::ack)) {
      if (auto reply = current_->sealer.seal(
              Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), AckStatus::accepted})) {
        in.reply = std::move(*reply);
        sending(now_s, MessageType::ack);
        ++stats_.telemetry_acks_sent;
      }
    }
  } else if (const auto* help = std::get_if<HelpRequest>(&opened.message)) {
    help_.push_back(*help);
    auto reply = current_->sealer.seal(  // current_: the frame confirmed it if it was pending
        Ack{static_cast<std::uint16_t>(opened.counter & 0xFFFF), AckStatus::accepted});
    if (reply) queue_reply(in, std::move(*reply), MessageType::ack, now_s);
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
