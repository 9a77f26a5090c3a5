#include "motor_controller.hpp"

#include <algorithm>
#include <cmath>

#include "firmware_version.hpp"

namespace rb5::motor {

namespace {

bool is_driving(Mode m) {
  return m == Mode::kVelocity || m == Mode::kSides;
}

/// Milliseconds from `earlier` to `later` on a wrapping clock; 0 if `later` is before.
std::uint32_t ms_between(std::uint32_t earlier, std::uint32_t later) {
  const auto d = static_cast<std::int32_t>(later - earlier);
  return d > 0 ? static_cast<std::uint32_t>(d) : 0u;
}

/// Two's-complement negation without signed overflow (INT32_MIN stays INT32_MIN).
std::int32_t negate(std::int32_t v) {
  return static_cast<std::int32_t>(0u - static_cast<std::uint32_t>(v));
}

float move_toward(float from, float to, float max_step) {
  return from + std::clamp(to - from, -max_step, max_step);
}

}  // namespace

MotorController::MotorController(const Limits& limits) : limits_(limits) {}

void MotorController::receive(const std::uint8_t* bytes, std::size_t size, std::uint32_t now_ms) {
  Message m;
  for (std::size_t i = 0; i < size; ++i) {
    const FrameParser::Result r = parser_.feed(bytes[i], m);
    if (r == FrameParser::Result::kMessage) {
      handle(m, now_ms);
    } else if (r == FrameParser::Result::kError) {
      Event e;
      e.type = Event::Type::kRxError;
      e.time_ms = now_ms;
      e.error = parser_.last_error();
      e.error_count = parser_.counters().errors();
      push_event(e);
    }
  }
}

void MotorController::handle(const Message& m, std::uint32_t now_ms) {
  const bool drive = m.type == MessageType::kDriveVelocity || m.type == MessageType::kDriveSides;
  if (drive && !configured_) {
    // A board that reset runs its boot defaults, not the host's limits and signs: it drives
    // only once a CONFIG has arrived since boot, so a reset the host has not yet noticed
    // cannot move the robot.
    ++drives_unconfigured_;
    Event e;
    e.type = Event::Type::kDriveUnconfigured;
    e.time_ms = now_ms;
    e.seq = m.seq;
    push_event(e);
    return;
  }
  const Mode old_mode = mode_;
  const SideDuty old_target = target_;
  switch (m.type) {
    case MessageType::kDriveVelocity:
      mode_ = Mode::kVelocity;
      target_ = mix_velocity(m.velocity, config_);
      break;
    case MessageType::kDriveSides:
      mode_ = Mode::kSides;
      target_ = {duty_from_wire(m.sides.left), duty_from_wire(m.sides.right)};
      break;
    case MessageType::kStop:
      mode_ = Mode::kStopped;
      target_ = {};
      stop_immediate_ = m.stop.immediate;
      break;
    case MessageType::kHeartbeat:
      // Keep-alive only: a live link thread in front of a hung planner must not keep the
      // motors running, so only a drive frame starts a command's lifetime.
      ++heartbeats_;
      return;
    case MessageType::kConfig:
      handle_config(m, now_ms);
      return;
    case MessageType::kStatus:
      return;  // our own kind of frame (a loopback): not a command
  }
  last_valid_ms_ = now_ms;
  last_command_seq_ = m.seq;
  command_lifetime_ms_ = config_.watchdog_ms;
  command_fade_ms_ = config_.watchdog_ramp_ms;
  // Repeated identical commands are the keep-alive; only a change is an event.
  if (mode_ != old_mode || target_.left != old_target.left || target_.right != old_target.right) {
    Event e;
    e.type = Event::Type::kCommand;
    e.time_ms = now_ms;
    e.mode = mode_;
    e.seq = m.seq;
    e.target = target_;
    push_event(e);
  }
}

void MotorController::handle_config(const Message& m, std::uint32_t now_ms) {
  Event e;
  e.time_ms = now_ms;
  e.seq = m.seq;
  const bool direction_change = m.config.invert_mask != config_.invert_mask ||
                                m.config.encoder_invert_mask != config_.encoder_invert_mask;
  if (direction_change && moving()) {
    // Reversing a driver (or an encoder) under way would reverse a motor in one tick with no
    // ramp, or flip the odometry mid-motion: refused whole, the host stops first.
    ++configs_rejected_;
    config_reject_ = ConfigReject::kDirectionWhileMoving;
    e.type = Event::Type::kConfigRejected;
    e.reject = config_reject_;
    push_event(e);
    return;
  }
  config_ = m.config;
  configured_ = true;
  ++config_generation_;
  config_reject_ = ConfigReject::kNone;
  e.type = Event::Type::kConfig;
  push_event(e);
}

bool MotorController::moving() const {
  return is_driving(mode_) || outputs_.duty.left != 0.0f || outputs_.duty.right != 0.0f;
}

void MotorController::fade_before_expiry(std::uint32_t since_valid_ms, SideDuty& duty) const {
  if (!is_driving(mode_) || command_fade_ms_ == 0) return;
  // Fade so that the outputs reach zero exactly when the command expires.
  const std::uint32_t remaining_ms = command_lifetime_ms_ - since_valid_ms;
  if (remaining_ms >= command_fade_ms_) return;
  const float envelope = static_cast<float>(remaining_ms) / static_cast<float>(command_fade_ms_);
  duty.left = std::clamp(duty.left, -envelope, envelope);
  duty.right = std::clamp(duty.right, -envelope, envelope);
}

void MotorController::step(const BoardInputs& in) {
  const std::uint32_t now = in.now_ms;
  const std::uint32_t dt_ms = have_step_ ? ms_between(last_step_ms_, now) : 0;
  last_step_ms_ = now;

  const std::uint32_t since_valid = ms_between(last_valid_ms_, now);
  if (is_driving(mode_) && since_valid >= command_lifetime_ms_) {
    mode_ = Mode::kWatchdog;
    target_ = {};
    ++watchdog_trips_;
    outputs_.duty = {};
    Event e;
    e.type = Event::Type::kWatchdogStop;
    e.time_ms = now;
    e.ms_since_last_valid = since_valid;
    push_event(e);
  }

  const float max_step =
      static_cast<float>(config_.ramp_milli_per_s) * 1e-6f * static_cast<float>(dt_ms);
  SideDuty duty{move_toward(outputs_.duty.left, target_.left, max_step),
                move_toward(outputs_.duty.right, target_.right, max_step)};
  if (mode_ == Mode::kWatchdog || (mode_ == Mode::kStopped && stop_immediate_)) duty = {};
  fade_before_expiry(since_valid, duty);
  outputs_.duty = duty;
  // Brake whenever stopped (STOP, expiry) so that the robot does not roll on a slope; coast
  // only while idle since boot.
  outputs_.pwm = to_driver_pwm(duty, config_.invert_mask, limits_.pwm_full,
                               mode_ == Mode::kIdle ? ZeroDuty::kCoast : ZeroDuty::kBrake);

  // The encoder signs apply to what is reported (odometry), not to the stall check.
  last_inputs_ = in;
  if (config_.encoder_invert_mask & 1u) last_inputs_.encoder_left = negate(in.encoder_left);
  if (config_.encoder_invert_mask & 2u) last_inputs_.encoder_right = negate(in.encoder_right);
  update_faults(in);

  const std::uint32_t since_status = ms_between(last_status_ms_, now);
  if (!have_step_ || since_status >= config_.status_period_ms) {
    // Keep the average rate when ticks come late; after a long stall restart instead of bursting.
    last_status_ms_ = (!have_step_ || since_status >= 2u * config_.status_period_ms)
                          ? now
                          : last_status_ms_ + config_.status_period_ms;
    queue_status();
  }
  have_step_ = true;
}

void MotorController::queue_status() {
  Message m;
  m.type = MessageType::kStatus;
  m.seq = status_seq_++;
  m.status = status();
  std::uint8_t wire[kMaxWireSize];
  const std::size_t n = encode_frame(m, wire, sizeof wire);
  queue_tx(wire, n);
}

void MotorController::update_faults(const BoardInputs& in) {
  std::uint8_t flags = 0;
  const float duty[2] = {outputs_.duty.left, outputs_.duty.right};
  const std::int32_t encoder[2] = {in.encoder_left, in.encoder_right};
  for (int side = 0; side < 2; ++side) {
    const bool driven = std::fabs(duty[side]) >= limits_.stall_duty;
    if (!driven || !stall_timing_[side] || encoder[side] != stall_encoder_[side]) {
      stall_timing_[side] = driven;
      stall_encoder_[side] = encoder[side];
      stall_since_ms_[side] = in.now_ms;
    } else if (ms_between(stall_since_ms_[side], in.now_ms) >= limits_.stall_ms) {
      flags |= side == 0 ? kFaultStallLeft : kFaultStallRight;
    }
  }
  if (in.battery_mv < limits_.battery_low_mv) flags |= kFaultBatteryLow;
  if (in.battery_mv > limits_.battery_high_mv) flags |= kFaultBatteryHigh;
  fault_flags_ = flags;
}

Status MotorController::status() const {
  Status s;
  s.uptime_ms = last_inputs_.now_ms;
  s.encoder_left = last_inputs_.encoder_left;
  s.encoder_right = last_inputs_.encoder_right;
  s.battery_mv = last_inputs_.battery_mv;
  s.fault_flags = fault_flags_;
  s.mode = mode_;
  s.target_left = duty_to_wire(target_.left);
  s.target_right = duty_to_wire(target_.right);
  s.output_left = duty_to_wire(outputs_.duty.left);
  s.output_right = duty_to_wire(outputs_.duty.right);
  s.last_command_seq = last_command_seq_;
  s.watchdog_trips = static_cast<std::uint16_t>(watchdog_trips_);
  const RxCounters& c = parser_.counters();
  s.rx_ok = static_cast<std::uint16_t>(c.ok);
  s.rx_crc_errors = static_cast<std::uint16_t>(c.crc);
  s.rx_framing_errors = static_cast<std::uint16_t>(c.framing);
  s.rx_oversize_errors = static_cast<std::uint16_t>(c.oversize);
  s.rx_invalid = static_cast<std::uint16_t>(c.invalid);
  s.firmware_major = kFirmwareMajor;
  s.firmware_minor = kFirmwareMinor;
  s.firmware_patch = kFirmwarePatch;
  s.config_generation = config_generation_;
  s.config_session = config_.session;
  s.configs_rejected = configs_rejected_;
  s.config_reject = config_reject_;
  return s;
}

void MotorController::queue_tx(const std::uint8_t* bytes, std::size_t size) {
  if (size == 0 || size > kTxCapacity - tx_size_) {
    ++tx_dropped_;  // whole frames only: a cut frame would cost the host a CRC error
    return;
  }
  for (std::size_t i = 0; i < size; ++i) tx_[(tx_head_ + tx_size_ + i) % kTxCapacity] = bytes[i];
  tx_size_ += size;
}

std::size_t MotorController::read_tx(std::uint8_t* out, std::size_t capacity) {
  const std::size_t n = std::min(capacity, tx_size_);
  for (std::size_t i = 0; i < n; ++i) out[i] = tx_[(tx_head_ + i) % kTxCapacity];
  tx_head_ = (tx_head_ + n) % kTxCapacity;
  tx_size_ -= n;
  return n;
}

void MotorController::push_event(const Event& e) {
  if (event_size_ == kEventCapacity) {
    ++events_dropped_;
    return;
  }
  events_[(event_head_ + event_size_) % kEventCapacity] = e;
  ++event_size_;
}

bool MotorController::pop_event(Event& out) {
  if (event_size_ == 0) return false;
  out = events_[event_head_];
  event_head_ = (event_head_ + 1) % kEventCapacity;
  --event_size_;
  return true;
}

}  // namespace rb5::motor
