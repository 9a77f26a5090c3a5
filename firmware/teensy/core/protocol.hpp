// The Jetson <-> Teensy motor protocol (docs/motor-protocol.md), shared by the firmware and the
// host so it is written once. A frame before framing:
//   version u8 | type u8 | seq u16 | payload (fixed size per type) | crc16 u16
// little-endian, CRC-16/CCITT-FALSE over everything before it; on the wire COBS(frame) 0x00.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cobs.hpp"

namespace rb5::motor {

/// 2: heartbeats no longer extend a drive command; CONFIG carries the encoder signs and a
/// host-chosen session id that STATUS echoes (a board reset shows as session 0).
constexpr std::uint8_t kProtocolVersion = 2;
constexpr std::size_t kHeaderSize = 4;
constexpr std::size_t kCrcSize = 2;
constexpr std::size_t kMaxPayloadSize = 48;
constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayloadSize + kCrcSize;
constexpr std::size_t kMaxEncodedSize = cobs_max_encoded_size(kMaxFrameSize);
/// Encoded frame plus its 0x00 delimiter: the most a sender ever writes for one message.
constexpr std::size_t kMaxWireSize = kMaxEncodedSize + 1;
/// Full-scale duty on the wire: side commands and duties are in units of 1/10000.
constexpr std::int16_t kDutyScale = 10000;

enum class MessageType : std::uint8_t {
  kDriveVelocity = 0x01,  ///< host -> board
  kDriveSides = 0x02,     ///< host -> board
  kStop = 0x03,           ///< host -> board
  kHeartbeat = 0x04,      ///< host -> board
  kConfig = 0x05,         ///< host -> board
  kStatus = 0x81,         ///< board -> host
};

/// Body velocity of base_link; the board mixes it to the two sides with its configuration.
struct DriveVelocity {
  std::int16_t linear_mmps = 0;
  std::int16_t angular_mradps = 0;  ///< positive = left turn
};

/// Duty per side, -10000..10000 (= -1..1 of full PWM).
struct DriveSides {
  std::int16_t left = 0;
  std::int16_t right = 0;
};

/// Link keep-alive only: it is counted (rx_ok) and never extends a drive command, whose lifetime
/// is the watchdog_ms in force when it arrived.
struct Heartbeat {
  std::uint16_t command_seq = 0;  ///< seq of the host's last DRIVE_* or STOP frame
};

struct Stop {
  bool immediate = false;  ///< true: outputs to zero at the next tick; false: along the ramp
};

constexpr std::uint16_t kMaxWatchdogMs = 1000;  ///< bound on a drive command's lifetime
constexpr std::uint8_t kDefaultInvertMask = 0x38;
constexpr std::uint8_t kDefaultEncoderInvertMask = 0x02;

/// Board configuration; the defaults are the firmware's boot values.
struct Config {
  std::uint16_t max_speed_mmps = 500;        ///< DRIVE_VELOCITY linear clamp
  std::uint16_t max_turn_rate_mradps = 800;  ///< DRIVE_VELOCITY angular clamp
  std::uint16_t track_width_mm = 650;        ///< effective (skid-steer) track for mixing
  std::uint16_t full_duty_speed_mmps = 600;  ///< wheel ground speed at duty 1.0
  std::uint16_t watchdog_ms = 300;           ///< lifetime of a drive command: outputs are zero
                                             ///< this long after it arrived (50..1000)
  std::uint16_t watchdog_ramp_ms = 100;      ///< outputs start fading this long before
  std::uint16_t ramp_milli_per_s = 2000;     ///< acceleration limit, 1/1000 duty per second
  std::uint16_t status_period_ms = 50;       ///< STATUS rate (20 Hz)
  /// Bit i set: driver i runs reversed. Boot default: the right set (drivers 3..5), because the
  /// right motors are mounted mirrored and wired like the left ones (rb5_motor/pins.h).
  std::uint8_t invert_mask = kDefaultInvertMask;
  /// Bit 0: left encoder counts negated, bit 1: right. Boot default: right (mirrored, as above).
  std::uint8_t encoder_invert_mask = kDefaultEncoderInvertMask;
  /// Chosen by the host, echoed in STATUS; 0 is reserved for "boot defaults, never configured".
  std::uint16_t session = 0;
};

/// What the board is doing (STATUS mode).
enum class Mode : std::uint8_t {
  kIdle = 0,      ///< no command since boot
  kVelocity = 1,  ///< DRIVE_VELOCITY in force
  kSides = 2,     ///< DRIVE_SIDES in force
  kStopped = 3,   ///< STOP received
  kWatchdog = 4,  ///< stopped by the watchdog; a new drive command is needed to move
};

/// STATUS fault_flags bits.
enum FaultFlag : std::uint8_t {
  kFaultStallLeft = 1u << 0,  ///< duty >= stall threshold but the encoder does not move
  kFaultStallRight = 1u << 1,
  kFaultBatteryLow = 1u << 2,   ///< below Limits::battery_low_mv
  kFaultBatteryHigh = 1u << 3,  ///< above Limits::battery_high_mv
  // Bits 4..7 are unused and always 0: the DRV8871 has no fault output to read.
};

/// Why the last CONFIG was refused (STATUS config_reject); the old configuration stays.
enum class ConfigReject : std::uint8_t {
  kNone = 0,
  kDirectionWhileMoving = 1,  ///< invert_mask or encoder_invert_mask changed while moving
};

struct Status {
  std::uint32_t uptime_ms = 0;
  std::int32_t encoder_left = 0;  ///< counts, wrap modulo 2^32
  std::int32_t encoder_right = 0;
  std::uint16_t battery_mv = 0;
  std::uint8_t fault_flags = 0;
  Mode mode = Mode::kIdle;
  std::int16_t target_left = 0;  ///< command in force, after mixing and limits (1/10000)
  std::int16_t target_right = 0;
  std::int16_t output_left = 0;  ///< duty applied now, after ramp and watchdog (1/10000)
  std::int16_t output_right = 0;
  std::uint16_t last_command_seq = 0;
  std::uint16_t watchdog_trips = 0;  ///< the counters wrap modulo 2^16
  std::uint16_t rx_ok = 0;
  std::uint16_t rx_crc_errors = 0;
  std::uint16_t rx_framing_errors = 0;  ///< invalid COBS, frame shorter than header + CRC
  std::uint16_t rx_oversize_errors = 0;
  std::uint16_t rx_invalid = 0;  ///< good CRC but bad version, type, length or value
  std::uint8_t firmware_major = 0;
  std::uint8_t firmware_minor = 0;
  std::uint8_t firmware_patch = 0;
  std::uint8_t config_generation = 0;  ///< +1 per accepted CONFIG
  std::uint16_t config_session = 0;    ///< session of the CONFIG in force; 0 = boot defaults
  std::uint8_t configs_rejected = 0;   ///< refused CONFIG frames since boot (wraps)
  ConfigReject config_reject = ConfigReject::kNone;  ///< reason of the last refusal
};

/// One decoded message: `type` says which member is meaningful (plain data, no union tricks).
struct Message {
  MessageType type = MessageType::kHeartbeat;
  std::uint16_t seq = 0;
  DriveVelocity velocity;
  DriveSides sides;
  Stop stop;
  Heartbeat heartbeat;
  Config config;
  Status status;
};

enum class DecodeResult : std::uint8_t {
  kOk = 0,
  kFraming,      ///< not valid COBS
  kTooShort,     ///< fewer bytes than header + CRC
  kOversize,     ///< longer than the largest frame
  kCrc,          ///< CRC mismatch
  kVersion,      ///< unknown protocol version
  kUnknownType,  ///< unknown message type
  kLength,       ///< payload size does not match the type
  kValue,        ///< a field out of its range
};

const char* to_string(DecodeResult result);
const char* to_string(Mode mode);
const char* to_string(MessageType type);
const char* to_string(ConfigReject reason);

/// Payload size of a message type, or -1 for an unknown type.
int payload_size(MessageType type);

/// Checks a CONFIG's ranges (watchdog 50..1000 ms, ramp <= watchdog, status 10..1000 ms,
/// non-zero speeds and ramp, invert_mask within six drivers, encoder_invert_mask two bits).
bool is_valid(const Config& config);

/// Serialises `message` as COBS + 0x00 delimiter into `out`. Returns the byte count, 0 if
/// `capacity` is too small (kMaxWireSize always suffices).
std::size_t encode_frame(const Message& message, std::uint8_t* out, std::size_t capacity);

/// Decodes one COBS-encoded frame (delimiter excluded) into `out`; `out` is untouched unless kOk.
DecodeResult decode_frame(const std::uint8_t* encoded, std::size_t size, Message& out);

}  // namespace rb5::motor
