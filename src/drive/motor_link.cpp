#include "drive/motor_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <thread>

#include "drive/wheel_command_conversion.hpp"

namespace rb5 {

using std::chrono::milliseconds;

MotorLink::MotorLink(MotorLinkOptions options) : options_(std::move(options)) {
  config_dirty_ = options_.config.has_value();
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
}

void MotorLink::stop(bool immediate) {
  if (intent_ != Intent::kStop || stop_immediate_ != immediate) intent_dirty_ = true;
  intent_ = Intent::kStop;
  stop_immediate_ = immediate;
}

void MotorLink::set_config(const motor::Config& config) {
  options_.config = config;
  config_dirty_ = true;
}

bool MotorLink::link_up() const {
  return latest_status_.has_value() && Clock::now() - last_status_time_ <= options_.status_timeout;
}

void MotorLink::try_open(Clock::time_point now) {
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
  // The board may have rebooted: repeat configuration and the command straight away.
  config_dirty_ = options_.config.has_value();
  intent_dirty_ = intent_ != Intent::kNone;
  // A leading delimiter ends any partial frame the board holds from before.
  const std::array<std::uint8_t, 1> flush{0};
  try {
    port_.write(flush);
  } catch (const SerialError& e) {
    lost(e, now);
  }
}

void MotorLink::lost(const SerialError& e, Clock::time_point now) {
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

void MotorLink::send_due(Clock::time_point now) {
  if (!port_.is_open()) return;
  try {
    if (config_dirty_ && options_.config) {
      motor::Message m;
      m.type = motor::MessageType::kConfig;
      m.config = *options_.config;
      send(m);
      config_dirty_ = false;
    }
    const auto period =
        intent_ == Intent::kNone ? options_.heartbeat_period : options_.command_period;
    if (!intent_dirty_ && now - last_send_ < period) return;
    motor::Message m;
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
    send(m);
    intent_dirty_ = false;
    last_send_ = now;
  } catch (const SerialError& e) {
    lost(e, now);
  }
}

void MotorLink::receive(std::span<const std::uint8_t> bytes, Clock::time_point now) {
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
    if (status_callback_) status_callback_(m.status);
  }
  // The parser keeps its counters across re-opens: a running total for the session.
  stats_.rx = parser_.counters();
}

void MotorLink::update(milliseconds max_wait) {
  const auto deadline = Clock::now() + max_wait;
  std::array<std::uint8_t, 256> buffer{};
  for (;;) {
    auto now = Clock::now();
    if (!port_.is_open()) try_open(now);
    send_due(now);
    now = Clock::now();
    if (now >= deadline) return;
    // Wake up for the next frame that is due, the next re-open attempt, or the deadline.
    const auto period =
        intent_ == Intent::kNone ? options_.heartbeat_period : options_.command_period;
    auto wake = std::min(deadline, last_send_ + period);
    if (!port_.is_open()) wake = std::min(deadline, next_open_);
    const auto wait =
        std::max(milliseconds(0), std::chrono::duration_cast<milliseconds>(wake - now));
    if (!port_.is_open()) {
      std::this_thread::sleep_for(wait);
      continue;
    }
    try {
      const std::size_t n = port_.read_some(buffer, std::max(wait, milliseconds(1)));
      receive({buffer.data(), n}, Clock::now());
    } catch (const SerialError& e) {
      lost(e, Clock::now());
    }
  }
}

}  // namespace rb5
