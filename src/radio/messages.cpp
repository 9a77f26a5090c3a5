#include "radio/messages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rb5::radio {
namespace {

constexpr double kPositionStepM = 0.02;
constexpr double kYawStepRad = 1e-4;
constexpr double kCoverageStepPercent = 0.5;
constexpr double kBatteryStepV = 0.2;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::int16_t quantize16(double value, double step) {
  const double q = std::round(value / step);
  return static_cast<std::int16_t>(std::clamp(q, -32768.0, 32767.0));
}
std::uint8_t quantize_u8(double value, double step) {
  return static_cast<std::uint8_t>(std::clamp(std::round(value / step), 0.0, 255.0));
}
std::uint8_t to_i8_bits(int value) {
  return static_cast<std::uint8_t>(static_cast<std::int8_t>(std::clamp(value, -128, 127)));
}
int from_i8_bits(std::uint8_t bits) {
  return static_cast<std::int8_t>(bits);
}

void put16(std::vector<std::uint8_t>& out, std::int16_t value) {
  const auto u = static_cast<std::uint16_t>(value);
  out.push_back(static_cast<std::uint8_t>(u & 0xFF));
  out.push_back(static_cast<std::uint8_t>(u >> 8));
}
std::int16_t get16(std::span<const std::uint8_t> in, std::size_t at) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(in[at] | (in[at + 1] << 8)));
}

void put64(std::vector<std::uint8_t>& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
std::uint64_t get64(std::span<const std::uint8_t> in) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= std::uint64_t{in[static_cast<std::size_t>(i)]} << (8 * i);
  return value;
}
std::string hex64(std::uint64_t value) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

bool position_fits(double x_m, double y_m) {
  const double limit = 32767 * kPositionStepM;
  return std::isfinite(x_m) && std::isfinite(y_m) && std::abs(x_m) <= limit &&
         std::abs(y_m) <= limit;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

}  // namespace

MessageType message_type(const Message& message) {
  return std::visit(Overloaded{
                        [](const DriveCommand&) { return MessageType::drive; },
                        [](const ModeCommand&) { return MessageType::mode; },
                        [](const PositionCommand&) { return MessageType::position; },
                        [](const HandBack&) { return MessageType::hand_back; },
                        [](const EstopRelease&) { return MessageType::estop_release; },
                        [](const Ack&) { return MessageType::ack; },
                        [](const Telemetry&) { return MessageType::telemetry; },
                        [](const HelpRequest&) { return MessageType::help_request; },
                        [](const MapTile&) { return MessageType::map_tile; },
                        [](const PathPreview&) { return MessageType::path_preview; },
                        [](const JoinRequest&) { return MessageType::join_request; },
                        [](const JoinAccept&) { return MessageType::join_accept; },
                        [](const Rejoin&) { return MessageType::rejoin; },
                    },
                    message);
}

std::optional<Direction> message_direction(MessageType type) {
  switch (type) {
    case MessageType::drive:
    case MessageType::mode:
    case MessageType::position:
    case MessageType::hand_back:
    case MessageType::estop_release:
    case MessageType::join_accept:
    case MessageType::rejoin:
      return Direction::uplink;
    case MessageType::telemetry:
    case MessageType::help_request:
    case MessageType::join_request:
    case MessageType::map_tile:
    case MessageType::path_preview:
      return Direction::downlink;
    case MessageType::ack:
      return std::nullopt;
  }
  return std::nullopt;
}

bool is_join_type(MessageType type) {
  return type == MessageType::join_request || type == MessageType::join_accept ||
         type == MessageType::rejoin;
}

bool needs_ack(MessageType type) {
  return type != MessageType::drive && type != MessageType::telemetry && type != MessageType::ack &&
         type != MessageType::map_tile && type != MessageType::path_preview &&
         !is_join_type(type);  // the join answers itself
}

std::optional<MessageType> answer_type(MessageType type) {
  if (needs_ack(type)) return MessageType::ack;
  switch (type) {
    case MessageType::join_request:
      return MessageType::join_accept;
    case MessageType::rejoin:
      return MessageType::join_request;
    case MessageType::join_accept:
      return MessageType::telemetry;
    default:
      return std::nullopt;
  }
}

std::optional<std::size_t> payload_size(std::uint8_t type_value) {
  switch (static_cast<MessageType>(type_value)) {
    case MessageType::drive:
      return 2;
    case MessageType::mode:
      return 1;
    case MessageType::position:
      return 4;
    case MessageType::hand_back:
      return 0;
    case MessageType::estop_release:
      return 0;
    case MessageType::ack:
      return 3;
    case MessageType::telemetry:
      return 14;
    case MessageType::help_request:
      return 5;
    case MessageType::join_request:
    case MessageType::join_accept:
      return 8;
    case MessageType::rejoin:
      return 0;
    case MessageType::map_tile:
      return 5 + kMapTileSide * kMapTileSide / 4;  // corner, cell size, 2 bits a cell
    case MessageType::path_preview:
      return 1 + 4 * kPathPreviewPoints;
  }
  return std::nullopt;
}

const char* to_string(MessageType type) {
  switch (type) {
    case MessageType::drive:
      return "drive";
    case MessageType::mode:
      return "mode";
    case MessageType::position:
      return "position";
    case MessageType::hand_back:
      return "hand_back";
    case MessageType::estop_release:
      return "estop_release";
    case MessageType::ack:
      return "ack";
    case MessageType::telemetry:
      return "telemetry";
    case MessageType::help_request:
      return "help_request";
    case MessageType::join_request:
      return "join_request";
    case MessageType::join_accept:
      return "join_accept";
    case MessageType::rejoin:
      return "rejoin";
    case MessageType::map_tile:
      return "map_tile";
    case MessageType::path_preview:
      return "path_preview";
  }
  return "unknown";
}

const char* to_string(TeleopMode mode) {
  switch (mode) {
    case TeleopMode::autonomous:
      return "autonomous";
    case TeleopMode::manual:
      return "manual";
    case TeleopMode::hold:
      return "hold";
    case TeleopMode::emergency_stop:
      return "emergency_stop";
  }
  return "unknown";
}

const char* to_string(RobotActivity activity) {
  switch (activity) {
    case RobotActivity::idle:
      return "idle";
    case RobotActivity::exploring:
      return "exploring";
    case RobotActivity::recovering:
      return "recovering";
    case RobotActivity::stuck:
      return "stuck";
    case RobotActivity::teleoperated:
      return "teleoperated";
    case RobotActivity::going_to_position:
      return "going_to_position";
    case RobotActivity::finished:
      return "finished";
  }
  return "unknown";
}

const char* to_string(AckStatus status) {
  switch (status) {
    case AckStatus::accepted:
      return "accepted";
    case AckStatus::refused_estop_latched:
      return "refused_estop_latched";
    case AckStatus::refused_invalid:
      return "refused_invalid";
  }
  return "unknown";
}

const char* to_string(HelpReason reason) {
  switch (reason) {
    case HelpReason::stuck:
      return "stuck";
    case HelpReason::recovery_failed:
      return "recovery_failed";
    case HelpReason::low_battery:
      return "low_battery";
    case HelpReason::fault:
      return "fault";
  }
  return "unknown";
}

std::string describe(const Message& message) {
  return std::visit(
      Overloaded{
          [](const DriveCommand& m) {
            return "drive turn=" + std::to_string(m.turn) + " forward=" + std::to_string(m.forward);
          },
          [](const ModeCommand& m) { return std::string("mode ") + to_string(m.mode); },
          [](const PositionCommand& m) {
            return "position x_m=" + number(m.x_m) + " y_m=" + number(m.y_m);
          },
          [](const HandBack&) { return std::string("hand_back"); },
          [](const EstopRelease&) { return std::string("estop_release"); },
          [](const Ack& m) {
            return "ack counter_low=" + std::to_string(m.acked_counter_low) +
                   " status=" + to_string(m.status);
          },
          [](const Telemetry& m) {
            return "telemetry x_m=" + number(m.x_m) + " y_m=" + number(m.y_m) +
                   " yaw_rad=" + number(m.yaw_rad) + " mode=" + to_string(m.mode) +
                   " activity=" + to_string(m.activity) +
                   " estop_latched=" + (m.estop_latched ? "1" : "0") +
                   " coverage_percent=" + number(m.coverage_percent) +
                   " battery_percent=" + std::to_string(m.battery_percent) +
                   " battery_v=" + number(m.battery_v) +
                   " uplink_rssi_dbm=" + std::to_string(m.uplink_rssi_dbm) +
                   " uplink_snr_db=" + std::to_string(m.uplink_snr_db) +
                   " uplink_lost=" + std::to_string(m.uplink_lost) +
                   " forgery_alarm=" + (m.forgery_alarm ? "1" : "0") +
                   " uplink_bad_mic=" + std::to_string(m.uplink_bad_mic);
          },
          [](const HelpRequest& m) {
            return std::string("help_request reason=") + to_string(m.reason) +
                   " x_m=" + number(m.x_m) + " y_m=" + number(m.y_m);
          },
          [](const JoinRequest& m) { return "join_request robot_nonce=" + hex64(m.robot_nonce); },
          [](const JoinAccept& m) { return "join_accept base_nonce=" + hex64(m.base_nonce); },
          [](const Rejoin&) { return std::string("rejoin"); },
          [](const MapTile& m) {
            int known = 0;
            for (auto c : m.cells) known += c != MapCell::unknown;
            return "map_tile x_m=" + number(m.origin_x_m) + " y_m=" + number(m.origin_y_m) +
                   " cell_cm=" + std::to_string(m.cell_cm) + " known=" + std::to_string(known);
          },
          [](const PathPreview& m) {
            std::string out = "path_preview count=" + std::to_string(m.count);
            // Appended piece by piece: GCC 12's -Wrestrict misfires on `" " + std::string&&`.
            for (int i = 0; i < std::clamp(m.count, 0, kPathPreviewPoints); ++i) {
              out += ' ';
              out += number(m.points[static_cast<std::size_t>(i)].x_m);
              out += ',';
              out += number(m.points[static_cast<std::size_t>(i)].y_m);
            }
            return out;
          },
      },
      message);
}

std::string validate_message(const Message& message) {
  return std::visit(
      Overloaded{
          [](const DriveCommand& m) -> std::string {
            if (m.turn < -100 || m.turn > 100)
              return "turn " + std::to_string(m.turn) + " is outside -100..100";
            if (m.forward < -100 || m.forward > 100)
              return "forward " + std::to_string(m.forward) + " is outside -100..100";
            return {};
          },
          [](const ModeCommand& m) -> std::string {
            return static_cast<unsigned>(m.mode) <= 3 ? "" : "unknown mode value";
          },
          [](const PositionCommand& m) -> std::string {
            return position_fits(m.x_m, m.y_m) ? "" : "position is not finite or beyond +-655 m";
          },
          [](const HandBack&) -> std::string { return {}; },
          [](const EstopRelease&) -> std::string { return {}; },
          [](const Ack& m) -> std::string {
            return static_cast<unsigned>(m.status) <= 2 ? "" : "unknown ack status";
          },
          [](const Telemetry& m) -> std::string {
            if (!position_fits(m.x_m, m.y_m)) return "pose is not finite or beyond +-655 m";
            if (!std::isfinite(m.yaw_rad) || std::abs(m.yaw_rad) > 3.2768)
              return "yaw is not finite or beyond +-pi";
            if (!(m.coverage_percent >= 0.0 && m.coverage_percent <= 100.0))
              return "coverage is outside 0..100 %";
            if (m.battery_percent < 0 || m.battery_percent > 100)
              return "battery percent is outside 0..100";
            if (!(m.battery_v >= 0.0 && m.battery_v <= 51.0))
              return "battery voltage outside 0..51 V";
            return {};
          },
          [](const HelpRequest& m) -> std::string {
            return position_fits(m.x_m, m.y_m) ? "" : "position is not finite or beyond +-655 m";
          },
          [](const JoinRequest&) -> std::string { return {}; },
          [](const JoinAccept&) -> std::string { return {}; },
          [](const Rejoin&) -> std::string { return {}; },
          [](const MapTile& m) -> std::string {
            if (m.cell_cm < 1 || m.cell_cm > 255)
              return "cell_cm " + std::to_string(m.cell_cm) + " is outside 1..255";
            if (!position_fits(m.origin_x_m, m.origin_y_m))
              return "tile corner is not finite or beyond +-655 m";
            for (auto c : m.cells)
              if (static_cast<unsigned>(c) > 2) return "a cell is not unknown, free or occupied";
            return {};
          },
          [](const PathPreview& m) -> std::string {
            if (m.count < 0 || m.count > kPathPreviewPoints)
              return "count " + std::to_string(m.count) + " is outside 0..8";
            for (const auto& p : m.points)
              if (!position_fits(p.x_m, p.y_m)) return "a point is not finite or beyond +-655 m";
            return {};
          },
      },
      message);
}

std::vector<std::uint8_t> encode_payload(const Message& message) {
  std::vector<std::uint8_t> out;
  std::visit(
      Overloaded{
          [&](const DriveCommand& m) {
            out.push_back(to_i8_bits(std::clamp(m.turn, -100, 100)));
            out.push_back(to_i8_bits(std::clamp(m.forward, -100, 100)));
          },
          [&](const ModeCommand& m) { out.push_back(static_cast<std::uint8_t>(m.mode)); },
          [&](const PositionCommand& m) {
            put16(out, quantize16(m.x_m, kPositionStepM));
            put16(out, quantize16(m.y_m, kPositionStepM));
          },
          [&](const HandBack&) {},
          [&](const EstopRelease&) {},
          [&](const Ack& m) {
            out.push_back(static_cast<std::uint8_t>(m.acked_counter_low & 0xFF));
            out.push_back(static_cast<std::uint8_t>(m.acked_counter_low >> 8));
            out.push_back(static_cast<std::uint8_t>(m.status));
          },
          [&](const Telemetry& m) {
            put16(out, quantize16(m.x_m, kPositionStepM));
            put16(out, quantize16(m.y_m, kPositionStepM));
            put16(out, quantize16(m.yaw_rad, kYawStepRad));
            // mode (2 bits) | activity (3 bits) << 2 | e-stop latched << 5
            out.push_back(static_cast<std::uint8_t>(
                (static_cast<unsigned>(m.mode) & 3u) |
                ((static_cast<unsigned>(m.activity) & 7u) << 2) | (m.estop_latched ? 0x20u : 0u) |
                (m.forgery_alarm ? 0x40u : 0u)));
            out.push_back(quantize_u8(m.coverage_percent, kCoverageStepPercent));
            out.push_back(static_cast<std::uint8_t>(std::clamp(m.battery_percent, 0, 100)));
            out.push_back(quantize_u8(m.battery_v, kBatteryStepV));
            out.push_back(to_i8_bits(m.uplink_rssi_dbm));
            out.push_back(to_i8_bits(m.uplink_snr_db));
            out.push_back(static_cast<std::uint8_t>(std::clamp(m.uplink_lost, 0, 255)));
            out.push_back(static_cast<std::uint8_t>(std::clamp(m.uplink_bad_mic, 0, 255)));
          },
          [&](const HelpRequest& m) {
            out.push_back(static_cast<std::uint8_t>(m.reason));
            put16(out, quantize16(m.x_m, kPositionStepM));
            put16(out, quantize16(m.y_m, kPositionStepM));
          },
          [&](const JoinRequest& m) { put64(out, m.robot_nonce); },
          [&](const JoinAccept& m) { put64(out, m.base_nonce); },
          [&](const Rejoin&) {},
          [&](const MapTile& m) {
            put16(out, quantize16(m.origin_x_m, kPositionStepM));
            put16(out, quantize16(m.origin_y_m, kPositionStepM));
            out.push_back(static_cast<std::uint8_t>(std::clamp(m.cell_cm, 1, 255)));
            for (std::size_t i = 0; i < m.cells.size(); i += 4) {
              unsigned byte = 0;
              for (std::size_t k = 0; k < 4; ++k)
                byte |= (static_cast<unsigned>(m.cells[i + k]) & 3u) << (2 * k);
              out.push_back(static_cast<std::uint8_t>(byte));
            }
          },
          [&](const PathPreview& m) {
            out.push_back(static_cast<std::uint8_t>(std::clamp(m.count, 0, kPathPreviewPoints)));
            for (const auto& p : m.points) {
              put16(out, quantize16(p.x_m, kPositionStepM));
              put16(out, quantize16(p.y_m, kPositionStepM));
            }
          },
      },
      message);
  return out;
}

PayloadResult decode_payload(MessageType type, std::span<const std::uint8_t> p) {
  const auto expected = payload_size(static_cast<std::uint8_t>(type));
  if (!expected) return {std::nullopt, "unknown message type"};
  if (p.size() != *expected)
    return {std::nullopt, std::string(to_string(type)) + " payload is " + std::to_string(p.size()) +
                              " bytes, expected " + std::to_string(*expected)};
  auto fail = [&](const std::string& what) {
    return PayloadResult{std::nullopt, std::string(to_string(type)) + ": " + what};
  };
  switch (type) {
    case MessageType::drive: {
      const DriveCommand m{from_i8_bits(p[0]), from_i8_bits(p[1])};
      if (auto e = validate_message(m); !e.empty()) return fail(e);
      return {m, {}};
    }
    case MessageType::mode:
      if (p[0] > 3) return fail("mode value " + std::to_string(p[0]) + " is not 0..3");
      return {ModeCommand{static_cast<TeleopMode>(p[0])}, {}};
    case MessageType::position:
      return {PositionCommand{get16(p, 0) * kPositionStepM, get16(p, 2) * kPositionStepM}, {}};
    case MessageType::hand_back:
      return {HandBack{}, {}};
    case MessageType::estop_release:
      return {EstopRelease{}, {}};
    case MessageType::ack:
      if (p[2] > 2) return fail("ack status " + std::to_string(p[2]) + " is not 0..2");
      return {Ack{static_cast<std::uint16_t>(p[0] | (p[1] << 8)), static_cast<AckStatus>(p[2])},
              {}};
    case MessageType::telemetry: {
      Telemetry m;
      m.x_m = get16(p, 0) * kPositionStepM;
      m.y_m = get16(p, 2) * kPositionStepM;
      m.yaw_rad = get16(p, 4) * kYawStepRad;
      if (p[6] & 0x80) return fail("state byte has its reserved bit 7 set");
      const unsigned activity = (p[6] >> 2) & 7u;
      if (activity > 6) return fail("activity value " + std::to_string(activity) + " is not 0..6");
      m.mode = static_cast<TeleopMode>(p[6] & 3u);
      m.activity = static_cast<RobotActivity>(activity);
      m.estop_latched = (p[6] & 0x20) != 0;
      if (p[7] > 200)
        return fail("coverage byte " + std::to_string(p[7]) + " is above 200 (100 %)");
      m.coverage_percent = p[7] * kCoverageStepPercent;
      if (p[8] > 100) return fail("battery percent " + std::to_string(p[8]) + " is above 100");
      m.battery_percent = p[8];
      m.battery_v = p[9] * kBatteryStepV;
      m.uplink_rssi_dbm = from_i8_bits(p[10]);
      m.uplink_snr_db = from_i8_bits(p[11]);
      m.uplink_lost = p[12];
      m.forgery_alarm = (p[6] & 0x40) != 0;
      m.uplink_bad_mic = p[13];
      return {m, {}};
    }
    case MessageType::help_request:
      if (p[0] > 3) return fail("help reason " + std::to_string(p[0]) + " is not 0..3");
      return {HelpRequest{static_cast<HelpReason>(p[0]), get16(p, 1) * kPositionStepM,
                          get16(p, 3) * kPositionStepM},
              {}};
    case MessageType::join_request:
      return {JoinRequest{get64(p)}, {}};
    case MessageType::join_accept:
      return {JoinAccept{get64(p)}, {}};
    case MessageType::rejoin:
      return {Rejoin{}, {}};
    case MessageType::map_tile: {
      MapTile m;
      m.origin_x_m = get16(p, 0) * kPositionStepM;
      m.origin_y_m = get16(p, 2) * kPositionStepM;
      if (p[4] == 0) return fail("cell size 0 cm");
      m.cell_cm = p[4];
      for (std::size_t i = 0; i < m.cells.size(); ++i) {
        const unsigned v = (p[5 + i / 4] >> (2 * (i % 4))) & 3u;
        if (v == 3) return fail("cell " + std::to_string(i) + " has the reserved value 3");
        m.cells[i] = static_cast<MapCell>(v);
      }
      return {m, {}};
    }
    case MessageType::path_preview: {
      PathPreview m;
      if (p[0] > kPathPreviewPoints)
        return fail("point count " + std::to_string(p[0]) + " is above 8");
      m.count = p[0];
      for (std::size_t i = 0; i < m.points.size(); ++i)
        m.points[i] = {get16(p, 1 + 4 * i) * kPositionStepM, get16(p, 3 + 4 * i) * kPositionStepM};
      return {m, {}};
    }
  }
  return {std::nullopt, "unknown message type"};
}

}  // namespace rb5::radio
