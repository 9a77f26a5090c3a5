// The link's messages as plain data, and their compact payload encoding (docs/radio-protocol.md).
// Uplink = base station -> robot, downlink = robot -> base station.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace rb5::radio {

enum class Direction : std::uint8_t { uplink = 0, downlink = 1 };

enum class MessageType : std::uint8_t {
  drive = 1,          ///< uplink, not acknowledged (superseded by the next one)
  mode = 2,           ///< uplink, acknowledged
  position = 3,       ///< uplink, acknowledged
  hand_back = 4,      ///< uplink, acknowledged
  estop_release = 5,  ///< uplink, acknowledged
  ack = 6,            ///< both directions
  join_request = 7,   ///< downlink: the robot's nonce, opens a session (session.hpp)
  join_accept = 8,    ///< uplink: the base station's nonce, completes it
  rejoin = 9,         ///< uplink: the base station has no session, asks the robot to join
  telemetry = 16,     ///< downlink, not acknowledged (periodic)
  help_request = 17,  ///< downlink, acknowledged by the base station
  map_tile = 18,      ///< downlink, not acknowledged: 16 x 16 cells of the explored grid
  path_preview = 19,  ///< downlink, not acknowledged: the path the robot follows now
};

enum class TeleopMode : std::uint8_t { autonomous = 0, manual = 1, hold = 2, emergency_stop = 3 };

/// What the explorer is doing (the telemetry's "state").
enum class RobotActivity : std::uint8_t {
  idle = 0,
  exploring = 1,
  recovering = 2,
  stuck = 3,  ///< no feasible path, recovery failed: waiting for a person
  teleoperated = 4,
  going_to_position = 5,
  finished = 6,
};

enum class HelpReason : std::uint8_t { stuck = 0, recovery_failed = 1, low_battery = 2, fault = 3 };

enum class AckStatus : std::uint8_t {
  accepted = 0,
  refused_estop_latched = 1,  ///< a mode change other than e-stop while the e-stop latches
  refused_invalid = 2,        ///< e.g. a position outside the map
};

/// Joystick as in the authors' code: each component -100..100. turn > 0 = right, forward > 0 =
/// ahead (see teleop_state_machine.hpp for the mapping to m/s and rad/s).
struct DriveCommand {
  int turn = 0;
  int forward = 0;
  bool operator==(const DriveCommand&) const = default;
};
struct ModeCommand {
  TeleopMode mode = TeleopMode::hold;
  bool operator==(const ModeCommand&) const = default;
};
/// Go to (x, y) in the map frame; 2 cm resolution, +-655 m.
struct PositionCommand {
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const PositionCommand&) const = default;
};
struct HandBack {
  bool operator==(const HandBack&) const = default;
};
struct EstopRelease {
  bool operator==(const EstopRelease&) const = default;
};
struct Ack {
  std::uint16_t acked_counter_low = 0;  ///< low 16 bits of the acknowledged frame's counter
  AckStatus status = AckStatus::accepted;
  bool operator==(const Ack&) const = default;
};
struct Telemetry {
  double x_m = 0.0;  ///< pose in map, 2 cm resolution
  double y_m = 0.0;
  double yaw_rad = 0.0;  ///< 1e-4 rad resolution
  TeleopMode mode = TeleopMode::autonomous;
  RobotActivity activity = RobotActivity::idle;
  bool estop_latched = false;
  double coverage_percent = 0.0;  ///< 0.5 % resolution
  int battery_percent = 0;        ///< 0..100
  double battery_v = 0.0;         ///< 0.2 V resolution, 0..51 V
  int uplink_rssi_dbm = 0;        ///< last authentic uplink frame, -128..127
  int uplink_snr_db = 0;          ///< -128..127
  int uplink_lost = 0;            ///< uplink frames missed by counter gaps (saturates at 255)
  bool forgery_alarm = false;     ///< uplink frames failed authentication in the last 10 s
  int uplink_bad_mic = 0;         ///< uplink frames that failed authentication (saturates at 255)
  bool operator==(const Telemetry&) const = default;
};
struct HelpRequest {
  HelpReason reason = HelpReason::stuck;
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const HelpRequest&) const = default;
};

/// One square tile of the robot's explored grid P for the base station's map: 16 x 16 cells of
/// `cell_cm`, row-major from the corner (row = +y). Over Wi-Fi at the grid's own resolution; over
/// LoRa as a coarse explored-area summary (large cells, one tile every tens of seconds).
inline constexpr int kMapTileSide = 16;
enum class MapCell : std::uint8_t { unknown = 0, free = 1, occupied = 2 };
struct MapTile {
  double origin_x_m = 0.0;  ///< corner of cell (0, 0), map frame, 2 cm resolution
  double origin_y_m = 0.0;
  int cell_cm = 10;  ///< cell side, 1..255 cm
  std::array<MapCell, kMapTileSide * kMapTileSide> cells{};
  bool operator==(const MapTile&) const = default;
};
/// The path the robot follows now (the current path function or the travel path), sampled as
/// up to 8 points ahead of the robot, map frame, 2 cm resolution. Unused points are zero.
inline constexpr int kPathPreviewPoints = 8;
struct PathPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  bool operator==(const PathPoint&) const = default;
};
struct PathPreview {
  int count = 0;  ///< 0..8 (0: no path, e.g. standing still)
  std::array<PathPoint, kPathPreviewPoints> points{};
  bool operator==(const PathPreview&) const = default;
};

/// Session set-up (session.hpp): authenticated with the join key, not a session key.
struct JoinRequest {
  std::uint64_t robot_nonce = 0;
  bool operator==(const JoinRequest&) const = default;
};
struct JoinAccept {
  std::uint64_t base_nonce = 0;
  bool operator==(const JoinAccept&) const = default;
};
struct Rejoin {
  bool operator==(const Rejoin&) const = default;
};

using Message =
    std::variant<DriveCommand, ModeCommand, PositionCommand, HandBack, EstopRelease, Ack, Telemetry,
                 HelpRequest, JoinRequest, JoinAccept, Rejoin, MapTile, PathPreview>;

MessageType message_type(const Message& message);
/// Which way a message type travels: uplink, downlink, or nullopt for both (acks).
std::optional<Direction> message_direction(MessageType type);
/// Join request, join accept, rejoin: sealed with the join key, outside the session counters.
bool is_join_type(MessageType type);
/// Whether the receiver acknowledges this type.
bool needs_ack(MessageType type);
/// The frame the peer sends straight back to one of this type (half duplex: the sender then
/// leaves it the channel): an ack, the join's next step (join request -> accept, rejoin ->
/// request, accept -> the robot's first session frame, telemetry), or nullopt.
std::optional<MessageType> answer_type(MessageType type);
/// Payload bytes of a type; nullopt for an unknown type value.
std::optional<std::size_t> payload_size(std::uint8_t type_value);
const char* to_string(MessageType type);
const char* to_string(TeleopMode mode);
const char* to_string(RobotActivity activity);
const char* to_string(AckStatus status);
const char* to_string(HelpReason reason);
std::string describe(const Message& message);  ///< one line for logs and `rb5 radio decode`

/// Empty when the message's fields fit the encoding, else what does not ("turn 120 is outside
/// -100..100").
std::string validate_message(const Message& message);
/// Payload bytes (validate first: out-of-range values are clamped).
std::vector<std::uint8_t> encode_payload(const Message& message);
/// Decodes and range-checks a payload of a known type; error names the field.
struct PayloadResult {
  std::optional<Message> message;
  std::string error;
};
PayloadResult decode_payload(MessageType type, std::span<const std::uint8_t> payload);

}  // namespace rb5::radio
