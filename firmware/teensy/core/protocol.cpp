#include "protocol.hpp"

#include "crc16.hpp"

namespace rb5::motor {

namespace {

constexpr int kVelocitySize = 4;
constexpr int kSidesSize = 4;
constexpr int kStopSize = 1;
constexpr int kHeartbeatSize = 2;
constexpr int kConfigSize = 20;
constexpr int kStatusSize = 46;

/// Little-endian writer into a fixed buffer (the caller sized it).
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void u8(std::uint8_t v) { p_[n_++] = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xFF));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v & 0xFFFF));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  std::size_t size() const { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t n_ = 0;
};

/// Little-endian reader; the caller checked the length.
class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t u8() { return p_[n_++]; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (u8() << 8));
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }

 private:
  const std::uint8_t* p_;
  std::size_t n_ = 0;
};

bool is_duty(std::int16_t v) {
  return v >= -kDutyScale && v <= kDutyScale;
}

void write_payload(const Message& m, Writer& w) {
  switch (m.type) {
    case MessageType::kDriveVelocity:
      w.i16(m.velocity.linear_mmps);
      w.i16(m.velocity.angular_mradps);
      break;
    case MessageType::kDriveSides:
      w.i16(m.sides.left);
      w.i16(m.sides.right);
      break;
    case MessageType::kStop:
      w.u8(m.stop.immediate ? 1 : 0);
      break;
    case MessageType::kHeartbeat:
      w.u16(m.heartbeat.command_seq);
      break;
    case MessageType::kConfig: {
      const Config& c = m.config;
      w.u16(c.max_speed_mmps);
      w.u16(c.max_turn_rate_mradps);
      w.u16(c.track_width_mm);
      w.u16(c.full_duty_speed_mmps);
      w.u16(c.watchdog_ms);
      w.u16(c.watchdog_ramp_ms);
      w.u16(c.ramp_milli_per_s);
      w.u16(c.status_period_ms);
      w.u8(c.invert_mask);
      w.u8(c.encoder_invert_mask);
      w.u16(c.session);
      break;
    }
    case MessageType::kStatus: {
      const Status& s = m.status;
      w.u32(s.uptime_ms);
      w.i32(s.encoder_left);
      w.i32(s.encoder_right);
      w.u16(s.battery_mv);
      w.u8(s.fault_flags);
      w.u8(static_cast<std::uint8_t>(s.mode));
      w.i16(s.target_left);
      w.i16(s.target_right);
      w.i16(s.output_left);
      w.i16(s.output_right);
      w.u16(s.last_command_seq);
      w.u16(s.watchdog_trips);
      w.u16(s.rx_ok);
      w.u16(s.rx_crc_errors);
      w.u16(s.rx_framing_errors);
      w.u16(s.rx_oversize_errors);
      w.u16(s.rx_invalid);
      w.u8(s.firmware_major);
      w.u8(s.firmware_minor);
      w.u8(s.firmware_patch);
      w.u8(s.config_generation);
      w.u16(s.config_session);
      w.u8(s.configs_rejected);
      w.u8(static_cast<std::uint8_t>(s.config_reject));
      break;
    }
  }
}

/// Reads and range-checks the payload of `m.type` into `m`.
bool read_payload(Reader& r, Message& m) {
  switch (m.type) {
    case MessageType::kDriveVelocity:
      m.velocity.linear_mmps = r.i16();
      m.velocity.angular_mradps = r.i16();
      return true;
    case MessageType::kDriveSides:
      m.sides.left = r.i16();
      m.sides.right = r.i16();
      return is_duty(m.sides.left) && is_duty(m.sides.right);
    case MessageType::kStop: {
      const std::uint8_t flags = r.u8();
      m.stop.immediate = (flags & 1u) != 0;
      return (flags & ~1u) == 0;
    }
    case MessageType::kHeartbeat:
      m.heartbeat.command_seq = r.u16();
      return true;
    case MessageType::kConfig: {
      Config& c = m.config;
      c.max_speed_mmps = r.u16();
      c.max_turn_rate_mradps = r.u16();
      c.track_width_mm = r.u16();
      c.full_duty_speed_mmps = r.u16();
      c.watchdog_ms = r.u16();
      c.watchdog_ramp_ms = r.u16();
      c.ramp_milli_per_s = r.u16();
      c.status_period_ms = r.u16();
      c.invert_mask = r.u8();
      c.encoder_invert_mask = r.u8();
      c.session = r.u16();
      return is_valid(c);
    }
    case MessageType::kStatus: {
      Status& s = m.status;
      s.uptime_ms = r.u32();
      s.encoder_left = r.i32();
      s.encoder_right = r.i32();
      s.battery_mv = r.u16();
      s.fault_flags = r.u8();
      const std::uint8_t mode = r.u8();
      s.mode = static_cast<Mode>(mode);
      s.target_left = r.i16();
      s.target_right = r.i16();
      s.output_left = r.i16();
      s.output_right = r.i16();
      s.last_command_seq = r.u16();
      s.watchdog_trips = r.u16();
      s.rx_ok = r.u16();
      s.rx_crc_errors = r.u16();
      s.rx_framing_errors = r.u16();
      s.rx_oversize_errors = r.u16();
      s.rx_invalid = r.u16();
      s.firmware_major = r.u8();
      s.firmware_minor = r.u8();
      s.firmware_patch = r.u8();
      s.config_generation = r.u8();
      s.config_session = r.u16();
      s.configs_rejected = r.u8();
      const std::uint8_t reject = r.u8();
      s.config_reject = static_cast<ConfigReject>(reject);
      return reject <= static_cast<std::uint8_t>(ConfigReject::kDirectionWhileMoving) &&
             (s.fault_flags & 0xF0u) == 0 && mode <= static_cast<std::uint8_t>(Mode::kWatchdog) &&
             is_duty(s.target_left) && is_duty(s.target_right) && is_duty(s.output_left) &&
             is_duty(s.output_right);
    }
  }
  return false;
}

}  // namespace

const char* to_string(DecodeResult result) {
  switch (result) {
    case DecodeResult::kOk:
      return "ok";
    case DecodeResult::kFraming:
      return "framing";
    case DecodeResult::kTooShort:
      return "too_short";
    case DecodeResult::kOversize:
      return "oversize";
    case DecodeResult::kCrc:
      return "crc";
    case DecodeResult::kVersion:
      return "version";
    case DecodeResult::kUnknownType:
      return "unknown_type";
    case DecodeResult::kLength:
      return "length";
    case DecodeResult::kValue:
      return "value";
  }
  return "?";
}

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::kIdle:
      return "idle";
    case Mode::kVelocity:
      return "velocity";
    case Mode::kSides:
      return "sides";
    case Mode::kStopped:
      return "stopped";
    case Mode::kWatchdog:
      return "watchdog";
  }
  return "?";
}

const char* to_string(MessageType type) {
  switch (type) {
    case MessageType::kDriveVelocity:
      return "drive_velocity";
    case MessageType::kDriveSides:
      return "drive_sides";
    case MessageType::kStop:
      return "stop";
    case MessageType::kHeartbeat:
      return "heartbeat";
    case MessageType::kConfig:
      return "config";
    case MessageType::kStatus:
      return "status";
  }
  return "?";
}

const char* to_string(ConfigReject reason) {
  switch (reason) {
    case ConfigReject::kNone:
      return "none";
    case ConfigReject::kDirectionWhileMoving:
      return "direction_while_moving";
  }
  return "?";
}

int payload_size(MessageType type) {
  switch (type) {
    case MessageType::kDriveVelocity:
      return kVelocitySize;
    case MessageType::kDriveSides:
      return kSidesSize;
    case MessageType::kStop:
      return kStopSize;
    case MessageType::kHeartbeat:
      return kHeartbeatSize;
    case MessageType::kConfig:
      return kConfigSize;
    case MessageType::kStatus:
      return kStatusSize;
  }
  return -1;
}

bool is_valid(const Config& c) {
  return c.max_speed_mmps > 0 && c.max_turn_rate_mradps > 0 && c.track_width_mm > 0 &&
         c.full_duty_speed_mmps > 0 && c.watchdog_ms >= 50 && c.watchdog_ms <= kMaxWatchdogMs &&
         c.watchdog_ramp_ms <= c.watchdog_ms && c.ramp_milli_per_s > 0 &&
         c.status_period_ms >= 10 && c.status_period_ms <= 1000 && (c.invert_mask & 0xC0u) == 0 &&
         (c.encoder_invert_mask & 0xFCu) == 0;
}

std::size_t encode_frame(const Message& message, std::uint8_t* out, std::size_t capacity) {
  std::uint8_t frame[kMaxFrameSize];
  Writer w(frame);
  w.u8(kProtocolVersion);
  w.u8(static_cast<std::uint8_t>(message.type));
  w.u16(message.seq);
  write_payload(message, w);
  const std::uint16_t crc = crc16_ccitt(frame, w.size());
  w.u16(crc);
  if (capacity < 1) return 0;
  const std::size_t n = cobs_encode(frame, w.size(), out, capacity - 1);
  if (n == 0) return 0;
  out[n] = 0;
  return n + 1;
}

DecodeResult decode_frame(const std::uint8_t* encoded, std::size_t size, Message& out) {
  if (size > kMaxEncodedSize) return DecodeResult::kOversize;
  std::uint8_t frame[kMaxFrameSize];
  const int n = cobs_decode(encoded, size, frame, sizeof frame);
  if (n < 0) return DecodeResult::kFraming;
  const auto len = static_cast<std::size_t>(n);
  if (len < kHeaderSize + kCrcSize) return DecodeResult::kTooShort;
  const std::uint16_t crc_wire = static_cast<std::uint16_t>(frame[len - 2] | (frame[len - 1] << 8));
  if (crc16_ccitt(frame, len - kCrcSize) != crc_wire) return DecodeResult::kCrc;
  Reader r(frame);
  if (r.u8() != kProtocolVersion) return DecodeResult::kVersion;
  Message m;
  m.type = static_cast<MessageType>(r.u8());
  m.seq = r.u16();
  const int expected = payload_size(m.type);
  if (expected < 0) return DecodeResult::kUnknownType;
  if (len - kHeaderSize - kCrcSize != static_cast<std::size_t>(expected)) {
    return DecodeResult::kLength;
  }
  if (!read_payload(r, m)) return DecodeResult::kValue;
  out = m;
  return DecodeResult::kOk;
}

}  // namespace rb5::motor
