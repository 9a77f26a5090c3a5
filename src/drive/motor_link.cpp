#include "drive/motor_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

#include "drive/wheel_command_conversion.hpp"

namespace rb5 {

using std::chrono::milliseconds;

namespace {

void check_range(const char* name, milliseconds value, milliseconds low, milliseconds high) {
  if (value < low || value > high) {
    throw std::invalid_argument("MotorLinkOptions." + std::string(name) + " = " +
                                std::to_string(value.count()) + " ms is not in [" +
                                std::to_string(low.count()) + ", " + std::to_string(high.count()) +
                                "] ms");
  }
}

bool same_directions(const motor::Config& a, const motor::Config& b) {
  return a.invert_mask == b.invert_mask && a.encoder_invert_mask == b.encoder_invert_mask;
}

std::uint16_t next_session(std::uint16_t s) {
  ++s;
  return s == 0 ? 1 : s;  // 0 means "boot defaults" in STATUS
}

}  // namespace

MotorLink::MotorLink(MotorLinkOptions options, const Clock& clock)
    : options_(std::move(options)), clock_(clock) {
  check_range("command_period", options_.command_period, milliseconds(1), milliseconds(1000));
  check_range("heartbeat_period", options_.heartbeat_period, milliseconds(1), milliseconds(1000));
  check_range("command_lifetime", options_.command_lifetime, milliseconds(1), milliseconds(5000));
  check_range("config_retry_period", options_.config_retry_period, milliseconds(10),
              milliseconds(5000));
  if (options_.config && !motor::is_valid(*options_.config)) {
    throw std::invalid_argument("MotorLinkOptions.config is out of range (docs/motor-protocol.md)");
  }
  // A random first session: a host restarted against a board still holding the last host's
  // session must not take that for its own.
  std::random_device entropy;
  session_ = next_session(static_cast<std::uint16_t>(entropy()));
  config_dirty_ = true;
}

void MotorLink::set_command(const WheelCommand& command) {
  const auto v = to_drive_velocity(command);
  if (!v) {
    stop();
    return;
  }
  if (intent_ != Intent::kVelocity || v->linear_mmps != velocity_.linear_mmps ||
      v->angular_mradps != velocity_.angular_mradps) {
    intent_dirty_ = true;
  }
  intent_ = Intent::kVelocity;
  velocity_ = *v;
  command_set_at_ = clock_.now();
}

void MotorLink::set_sides(double left, double right) {
  const auto s = to_drive_sides(left, right);
  if (!s) {
    stop();
    return;
  }
  if (intent_ != Intent::kSides || s->left != sides_.left || s->right != sides_.right) {
    intent_dirty_ = true;
  }
  intent_ = Intent::kSides;
  sides_ = *s;
  command_set_at_ = clock_.now();
}

void MotorLink::stop(bool immediate) {
  if (intent_ != Intent::kStop || stop_immediate_ != immediate) intent_dirty_ = true;
  intent_ = Intent::kStop;
  stop_immediate_ = immediate;
}

void MotorLink::set_config(const motor::Config& config) {
  if (!motor::is_valid(config)) {
    throw std::invalid_argument("MotorLink::set_config: configuration out of range");
  }
  options_.config = config;
  session_ = next_session(session_);
  config_confirmed_ = false;
  config_dirty_ = true;
}

motor::Config MotorLink::wanted_config() const {
  motor::Config c = options_.config.value_or(motor::Config{});
  c.session = session_;
  return c;
}

bool MotorLink::hold_drive() const {
  // Unknown board state (just opened, or it reset) or a direction change pending: the board
  // must have our configuration before it drives (it refuses directions while moving anyway).
  if (config_confirmed_) return false;
  return !board_config_ || !same_directions(*board_config_, wanted_config());
}

void MotorLink::check_session(const motor::Status& status) {
  // The board's refusal counter (it restarts at a reset or with another board: re-based then).
  const bool refused = last_configs_rejected_ && status.configs_rejected != *last_configs_rejected_;
  last_configs_rejected_ = status.configs_rejected;
  if (refused && status.config_reject != motor::ConfigReject::kNone) {
    ++stats_.configs_rejected;
    spdlog::warn("motor link: the board refused CONFIG ({}); holding drive until it is at rest",
                 motor::to_string(status.config_reject));
  }
  if (status.config_session == session_) {
    if (!config_confirmed_) {
      config_confirmed_ = true;
      board_config_ = wanted_config();
      intent_dirty_ = intent_ != Intent::kNone;  // a held command goes out now
    }
    return;
  }
  if (!config_confirmed_) return;  // still waiting for our CONFIG to arrive
  // It had our session and lost it: a reset (session 0, boot defaults) or another host.
  ++stats_.board_resets;
  spdlog::warn(
      "motor link: the board reports session {} instead of {} ({}): re-sending CONFIG "
      "before any drive",
      status.config_session, session_,
      status.config_session == 0 ? "it reset" : "configured by someone else");
  config_confirmed_ = false;
  board_config_.reset();
  last_configs_rejected_.reset();
  config_dirty_ = true;
}

bool MotorLink::link_up() const {
  return latest_status_.has_value() && clock_.now() - last_status_time_ <= options_.status_timeout;
}

void MotorLink::try_open(TimePoint now) {
  if (now < next_open_) return;
  next_open_ = now + options_.reconnect_period;
  try {
    port_.open(options_.serial);
  } catch (const SerialError& e) {
    if (stats_.last_error != e.what()) spdlog::debug("motor link: {}", e.what());
    stats_.last_error = e.what();
    return;
  }
  ++stats_.opens;
  parser_.reset();
  last_status_seq_.reset();
  spdlog::info("motor link: opened {} at {} baud", options_.serial.device, options_.serial.baud);
  // The board may have rebooted: configure it again before any drive command.
  config_dirty_ = true;
  config_confirmed_ = false;
  board_config_.reset();
  last_configs_rejected_.reset();
  intent_dirty_ = intent_ != Intent::kNone;
  // A leading delimiter ends any partial frame the board holds from before.
  const std::array<std::uint8_t, 1> flush{0};
  try {
    port_.write(flush);
  } catch (const SerialError& e) {
    lost(e, now);
  }
}

void MotorLink::lost(const SerialError& e, TimePoint now) {
  ++stats_.disconnects;
  stats_.last_error = e.what();
  spdlog::warn("motor link: {} (retrying every {} ms)", e.what(),
               options_.reconnect_period.count());
  port_.close();
  next_open_ = now + options_.reconnect_period;
}

void MotorLink::send(motor::Message message) {
  message.seq = next_seq_++;
  std::array<std::uint8_t, motor::kMaxWireSize> wire{};
  const std::size_t n = motor::encode_frame(message, wire.data(), wire.size());
  port_.write({wire.data(), n});
  ++stats_.frames_sent;
  if (message.type == motor::MessageType::kDriveVelocity ||
      message.type == motor::MessageType::kDriveSides ||
      message.type == motor::MessageType::kStop) {
    last_command_seq_ = message.seq;
  }
}

void MotorLink::send_config_due(TimePoint now) {
  if (config_confirmed_) return;
  if (!config_dirty_ && now - last_config_sent_ < options_.config_retry_period) return;
  motor::Message m;
  m.type = motor::MessageType::kConfig;
  m.config = wanted_config();
  send(m);
  ++stats_.configs_sent;
  config_dirty_ = false;
  last_config_sent_ = now;
}

void MotorLink::expire_command(TimePoint now) {
  const bool driving = intent_ == Intent::kVelocity || intent_ == Intent::kSides;
  if (!driving || now - command_set_at_ <= options_.command_lifetime) return;
  // The caller stopped refreshing its command (a hung planner): stop rather than drive on it.
  spdlog::warn("motor link: drive command not refreshed for {} ms: stopping",
               std::chrono::duration_cast<milliseconds>(now - command_set_at_).count());
  ++stats_.commands_expired;
  intent_ = Intent::kStop;
  stop_immediate_ = false;
  intent_dirty_ = true;
}

motor::Message MotorLink::command_message() const {
  motor::Message m;
  const bool driving = intent_ == Intent::kVelocity || intent_ == Intent::kSides;
  if (driving && hold_drive()) {
    m.type = motor::MessageType::kStop;  // held until the board has our configuration
    m.stop.immediate = false;
    return m;
  }
  switch (intent_) {
    case Intent::kNone:
      m.type = motor::MessageType::kHeartbeat;
      m.heartbeat.command_seq = last_command_seq_;
      break;
    case Intent::kVelocity:
      m.type = motor::MessageType::kDriveVelocity;
      m.velocity = velocity_;
      break;
    case Intent::kSides:
      m.type = motor::MessageType::kDriveSides;
      m.sides = sides_;
      break;
    case Intent::kStop:
      m.type = motor::MessageType::kStop;
      m.stop.immediate = stop_immediate_;
      break;
  }
  return m;
}

void MotorLink::send_due(TimePoint now) {
  if (!port_.is_open()) return;
  try {
    send_config_due(now);
    expire_command(now);
    const auto period =
        intent_ == Intent::kNone ? options_.heartbeat_period : options_.command_period;
    if (!intent_dirty_ && now - last_send_ < period) return;
    send(command_message());
    intent_dirty_ = false;
    last_send_ = now;
  } catch (const SerialError& e) {
    lost(e, now);
  }
}

void MotorLink::receive(std::span<const std::uint8_t> bytes, TimePoint now) {
  motor::Message m;
  for (const std::uint8_t byte : bytes) {
    if (parser_.feed(byte, m) != motor::FrameParser::Result::kMessage) continue;
    if (m.type != motor::MessageType::kStatus) {
      ++stats_.unexpected;
      continue;
    }
    if (last_status_seq_) {
      stats_.status_lost += static_cast<std::uint16_t>(m.seq - *last_status_seq_ - 1u);
    }
    last_status_seq_ = m.seq;
    ++stats_.status_received;
    latest_status_ = m.status;
    last_status_time_ = now;
    check_session(m.status);
    if (status_callback_) status_callback_(m.status);
  }
  // The parser keeps its counters across re-opens: a running total for the session.
  stats_.rx = parser_.counters();
}

void MotorLink::read_available(std::span<std::uint8_t> buffer, milliseconds wait) {
  try {
    const std::size_t n = port_.read_some(buffer, wait);
    receive({buffer.data(), n}, clock_.now());
  } catch (const SerialError& e) {
    lost(e, clock_.now());
  }
}

void MotorLink::update(milliseconds max_wait) {
  // Ends at max_wait on the link's clock or on the wall, whichever comes first: on a simulated
  // clock that stands still meanwhile, the wall bounds the call.
  const auto deadline = clock_.now() + max_wait;
  const auto wall_deadline = std::chrono::steady_clock::now() + max_wait;
  std::array<std::uint8_t, 256> buffer{};
  for (;;) {
    auto now = clock_.now();
    if (!port_.is_open()) try_open(now);
    send_due(now);
    now = clock_.now();
    const auto wall_now = std::chrono::steady_clock::now();
    if (now >= deadline || wall_now >= wall_deadline) {
      // What has arrived is read even by update(0 ms): STATUS keeps link_up() current.
      if (port_.is_open()) read_available(buffer, milliseconds(0));
      return;
    }
    // Wake up for the next frame that is due, the next re-open attempt, or the deadline.
    const auto period =
        intent_ == Intent::kNone ? options_.heartbeat_period : options_.command_period;
    auto wake = std::min(deadline, last_send_ + period);
    if (intent_ == Intent::kVelocity || intent_ == Intent::kSides) {
      wake = std::min(wake, command_set_at_ + options_.command_lifetime + milliseconds(1));
    }
    if (!config_confirmed_) wake = std::min(wake, last_config_sent_ + options_.config_retry_period);
    if (!port_.is_open()) wake = std::min(deadline, next_open_);
    const auto wait =
        std::max(milliseconds(0),
                 std::min(std::chrono::duration_cast<milliseconds>(wake - now),
                          std::min(std::chrono::ceil<milliseconds>(wall_deadline - wall_now),
                                   clock_.wait_slice())));
    if (!port_.is_open()) {
      std::this_thread::sleep_for(wait);
      continue;
    }
    read_available(buffer, std::max(wait, milliseconds(1)));
  }
}

}  // namespace rb5
