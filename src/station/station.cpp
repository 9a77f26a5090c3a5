#include "station/station.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include "radio/airtime.hpp"

namespace rb5::station {
namespace {

bool is_estop(const radio::Message& message) {
  const auto* mode = std::get_if<radio::ModeCommand>(&message);
  return mode && mode->mode == radio::TeleopMode::emergency_stop;
}

using nlohmann::json;

/// Drive messages are logged when the stick starts, and then at most once a second (with how
/// many came meanwhile): every one at 5-20 Hz would bury the other events.
constexpr double kDriveLogInterval_s = 1.0;

double unix_time_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

template <typename T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

radio::BaseLinkConfig link_config(const StationCoreConfig& c, std::uint8_t id) {
  radio::BaseLinkConfig out;
  out.robot_id = id;
  out.timing = c.timing;
  out.lora = c.lora;
  return out;
}

}  // namespace

std::string validate(const StationCoreConfig& c) {
  if (c.robots.empty()) return "no robots configured";
  std::set<int> ids;
  for (const auto& r : c.robots)
    if (!ids.insert(r.id).second) return "robot id " + std::to_string(r.id) + " appears twice";
  if (!(c.timing.drive_interval_s > 0.0) || c.timing.drive_interval_s > 5.0)
    return "drive interval must be in (0, 5] s";
  if (!(c.joystick_hold_s >= 0.1 && c.joystick_hold_s <= 5.0))
    return "joystick_hold_s must be 0.1..5 s";
  if (!(c.release_zero_s >= 0.0 && c.release_zero_s <= 5.0)) return "release_zero_s must be 0..5 s";
  if (!(c.link_lost_s > 0.0 && c.link_lost_s <= 3600.0))
    return "link_lost_s must be in (0, 3600] s";
  if (c.log_keep < 100) return "log_keep must be at least 100";
  return {};
}

Station::Station(StationCoreConfig config, std::ostream* log_file, radio::NonceSource nonces)
    : config_(std::move(config)), log_(log_file, config_.log_keep) {
  if (auto e = validate(config_); !e.empty()) throw std::invalid_argument("station: " + e);
  robots_.reserve(config_.robots.size());
  for (const auto& r : config_.robots) {
    robots_.emplace_back(radio::BaseLink(r.key, link_config(config_, r.id), nonces));
    robots_.back().status.id = r.id;
  }
}

std::optional<std::size_t> Station::index_of(int robot_id) const {
  for (std::size_t i = 0; i < robots_.size(); ++i)
    if (robots_[i].status.id == robot_id) return i;
  return std::nullopt;
}

void Station::note(double now_s, const std::string& event, json fields) {
  fields["time"] = unix_time_s();
  log_.write(now_s, event, std::move(fields));
}

std::vector<json> Station::events_since(std::size_t from, std::size_t* next) const {
  const auto& recent = log_.recent();
  const std::size_t first = log_.total() - recent.size();
  std::vector<json> out;
  for (std::size_t seq = std::max(from, first); seq < log_.total(); ++seq) {
    json e = recent[seq - first];
    e["seq"] = seq;
    out.push_back(std::move(e));
  }
  if (next) *next = log_.total();
  return out;
}

std::optional<std::vector<std::uint8_t>> Station::next_frame(std::size_t index, double now_s) {
  Robot& r = robots_.at(index);
  auto frame = r.link.next_frame(now_s);
  if (frame && r.stick_changed) note_on_air(r, *frame, now_s);
  collect(r, now_s);
  return frame;
}

void Station::note_on_air(Robot& r, const std::vector<std::uint8_t>& frame, double now_s) {
  const auto header = radio::parse_frame_header(frame, r.link.mic_bytes()).header;
  if (!header || header->type != radio::MessageType::drive) return;
  r.stick_changed = false;
  json fields = {{"robot", r.status.id}, {"in_station_ms", (now_s - r.stick_changed_s) * 1000.0}};
  // The page stamps its input event with its wall clock: the same clock on the same laptop.
  if (r.stick_browser_t_ms > 0.0)
    fields["from_input_ms"] = unix_time_s() * 1000.0 - r.stick_browser_t_ms;
  note(now_s, "drive_on_air", std::move(fields));
}

Station::FrameResult Station::on_frame(std::size_t index, const radio::ReceivedFrame& frame,
                                       double now_s) {
  Robot& r = robots_.at(index);
  auto in = r.link.on_frame(frame.bytes, now_s);
  FrameResult out{in.result.frame.has_value(), std::move(in.reply)};
  if (!in.result.frame) {
    // Unanswered and harmless; the forgery alarm and counts are in the state.
    if (in.result.reason == radio::RejectReason::bad_mic)
      note(now_s, "radio_rejected", {{"robot", r.status.id}, {"error", in.result.error}});
    return out;
  }
  RobotStatus& s = r.status;
  if (s.link_lost) note(now_s, "link_restored", {{"robot", s.id}});
  s.link_lost = false;
  s.last_heard_s = now_s;
  if (frame.rssi_dbm) s.downlink_rssi_dbm = frame.rssi_dbm;
  if (frame.snr_db) s.downlink_snr_db = frame.snr_db;
  const auto& opened = *in.result.frame;
  if (!radio::is_join_type(opened.header.type)) s.downlink_loss.accepted(opened.counter);
  if (const auto* t = std::get_if<radio::Telemetry>(&opened.message)) {
    const bool was_latched = s.telemetry && s.telemetry->estop_latched;
    if (!s.telemetry || robot_state_name(*s.telemetry) != robot_state_name(*t))
      note(now_s, "robot_state", {{"robot", s.id}, {"state", robot_state_name(*t)}});
    if (t->estop_latched && !was_latched) note(now_s, "estop_latched", {{"robot", s.id}});
    if (t->estop_latched) r.estop_wanted = false;  // the robot says so: nothing more to send
    s.telemetry = *t;
    s.add_track_point(now_s, t->x_m, t->y_m);
  } else if (const auto* tile = std::get_if<radio::MapTile>(&opened.message)) {
    if (!r.map.add(*tile, map_seq_++) && r.map.dropped() == 1)
      note(now_s, "map_full", {{"robot", s.id}, {"tiles", r.map.size()}});
  } else if (const auto* path = std::get_if<radio::PathPreview>(&opened.message)) {
    r.map.set_path(*path);
  }
  collect(r, now_s);
  return out;
}

void Station::collect(Robot& r, double now_s) {
  RobotStatus& s = r.status;
  if (r.link.stats().sessions != r.sessions_seen) {
    r.sessions_seen = r.link.stats().sessions;
    s.downlink_loss.reset();
    note(now_s, "session", {{"robot", s.id}, {"sessions", r.sessions_seen}});
  }
  for (const auto& help : r.link.take_help_requests()) {
    s.help.push_back({now_s, help});
    s.help_active = true;
    note(now_s, "help_request",
         {{"robot", s.id},
          {"reason", radio::to_string(help.reason)},
          {"x", help.x_m},
          {"y", help.y_m}});
  }
  for (const auto& report : r.link.take_reports()) {
    const bool estop = is_estop(report.message);
    r.commands_waiting = std::max(0, r.commands_waiting - 1);
    if (estop) r.estops_waiting = std::max(0, r.estops_waiting - 1);
    note(now_s, report.delivered ? "ack" : "undelivered",
         {{"robot", s.id},
          {"command", radio::describe(report.message)},
          {"status", radio::to_string(report.status)},
          {"attempts", report.attempts}});
    if (estop && report.delivered) r.estop_wanted = false;
    if (estop && !report.delivered && r.estop_wanted) {
      r.link.send_command(report.message);  // an e-stop is never given up on
      ++r.commands_waiting;
      ++r.estops_waiting;
      note(now_s, "retry", {{"robot", s.id}, {"command", "estop"}});
    }
  }
}

void Station::tick(double now_s) {
  for (Robot& r : robots_) {
    RobotStatus& s = r.status;
    if (r.stick && now_s > r.stick_until_s) {
      // The page stopped sending (released, closed, or its network went): zero, then nothing.
      if (*r.stick != radio::DriveCommand{})
        note(now_s, "drive_timeout", {{"robot", s.id}, {"user", r.driver}});
      r.stick.reset();
      r.zero_until_s = now_s + config_.release_zero_s;
    }
    if (r.stick)
      r.link.set_joystick(r.stick);
    else if (now_s < r.zero_until_s)
      r.link.set_joystick(radio::DriveCommand{});
    else
      r.link.set_joystick(std::nullopt);
    const double heard = s.last_heard_s.value_or(-1e300);
    if (!s.link_lost && s.last_heard_s && now_s - heard > config_.link_lost_s) {
      s.link_lost = true;
      note(now_s, "link_lost", {{"robot", s.id}, {"quiet_s", now_s - heard}});
    }
    collect(r, now_s);
  }
}

json Station::fail(const ClientMessage& m, const std::string& error) const {
  return {{"type", "error"}, {"id", m.id}, {"command", to_string(m.command)}, {"error", error}};
}

json Station::handle(const Identity& who, const ClientMessage& m, double now_s) {
  if (m.command == ClientCommand::ping)
    return {{"type", "pong"}, {"id", m.id}, {"t", m.browser_time}, {"station_s", now_s}};
  if (needs_drive_right(m.command) && !who.can_drive()) {
    note(now_s, "refused",
         {{"user", who.user}, {"command", to_string(m.command)}, {"error", "no drive right"}});
    return fail(m, who.user.empty() ? "log in with a user that has the drive right"
                                    : "user " + who.user + " may only watch");
  }
  if (m.command == ClientCommand::estop && !m.robot) {
    for (Robot& r : robots_) act(r, who, m, now_s);
    return {{"type", "result"}, {"id", m.id}, {"command", "estop"}, {"ok", true}};
  }
  const auto index = index_of(*m.robot);
  if (!index) return fail(m, "robot " + std::to_string(*m.robot) + " is not configured");
  return act(robots_[*index], who, m, now_s);
}

void Station::send(Robot& r, const radio::Message& message, const Identity& who, double now_s) {
  r.link.send_command(message);
  ++r.commands_waiting;
  if (is_estop(message)) ++r.estops_waiting;
  note(now_s, "control",
       {{"robot", r.status.id}, {"user", who.user}, {"command", radio::describe(message)}});
}

json Station::act(Robot& r, const Identity& who, const ClientMessage& m, double now_s) {
  const bool someone_else = !r.driver.empty() && r.driver != who.user;
  const auto ok = [&] {
    return json{{"type", "result"},
                {"id", m.id},
                {"command", to_string(m.command)},
                {"robot", r.status.id},
                {"ok", true}};
  };
  using radio::ModeCommand;
  using radio::TeleopMode;
  switch (m.command) {
    case ClientCommand::estop:
      // Anyone with the drive right may stop any robot, driver or not. Never refused; one
      // already on its way is retried until acknowledged, so a second press adds nothing.
      r.estop_wanted = true;
      r.stick.reset();
      r.zero_until_s = now_s + config_.release_zero_s;
      if (r.estops_waiting == 0) send(r, ModeCommand{TeleopMode::emergency_stop}, who, now_s);
      return ok();
    default:
      break;
  }
  const bool queues = m.command != ClientCommand::drive && m.command != ClientCommand::ack_help;
  if (queues && r.commands_waiting >= kMaxCommandsWaiting)
    return fail(m, "robot " + std::to_string(r.status.id) + " has " +
                       std::to_string(r.commands_waiting) +
                       " commands still waiting for the link; try again when they are through");
  switch (m.command) {
    case ClientCommand::take_over:
      if (someone_else && !m.force)
        return fail(m, "robot " + std::to_string(r.status.id) + " is driven by " + r.driver +
                           "; take it over explicitly (force) to drive it");
      if (someone_else)
        note(now_s, "taken_from", {{"robot", r.status.id}, {"user", who.user}, {"from", r.driver}});
      r.driver = who.user;
      r.status.help_active = false;
      send(r, ModeCommand{TeleopMode::manual}, who, now_s);
      return ok();
    case ClientCommand::drive:
      if (r.driver != who.user)
        return fail(m, r.driver.empty()
                           ? "take over robot " + std::to_string(r.status.id) + " before driving it"
                           : "robot " + std::to_string(r.status.id) + " is driven by " + r.driver);
      drive(r, who, m, now_s);
      return ok();
    default:
      break;
  }
  if (someone_else)
    return fail(m, "robot " + std::to_string(r.status.id) + " is driven by " + r.driver +
                       "; take it over explicitly first");
  switch (m.command) {
    case ClientCommand::hand_back:
      r.driver.clear();
      r.stick.reset();
      send(r, radio::HandBack{}, who, now_s);
      break;
    case ClientCommand::hold:
      r.stick.reset();
      send(r, ModeCommand{TeleopMode::hold}, who, now_s);
      break;
    case ClientCommand::estop_release:
      r.estop_wanted = false;
      send(r, radio::EstopRelease{}, who, now_s);
      break;
    case ClientCommand::position:
      r.stick.reset();
      send(r, radio::PositionCommand{m.x_m, m.y_m}, who, now_s);
      break;
    case ClientCommand::ack_help:
      r.status.help_active = false;
      note(now_s, "help_seen", {{"robot", r.status.id}, {"user", who.user}});
      break;
    default:
      return fail(m, "not a robot command");
  }
  return ok();
}

void Station::drive(Robot& r, const Identity& who, const ClientMessage& m, double now_s) {
  const radio::DriveCommand command{m.turn, m.forward};
  const bool starting = !r.stick;
  if (!r.stick || *r.stick != command) {
    r.stick_changed = true;
    r.stick_changed_s = now_s;
    // The same input event's time again (a held key re-sent after the station let the stick go:
    // hold timeout, e-stop) is no new input: no latency to measure from it.
    r.stick_browser_t_ms = m.browser_time != r.stick_browser_t_ms ? m.browser_time : 0.0;
  }
  r.stick = command;
  r.stick_until_s = now_s + config_.joystick_hold_s;
  r.link.set_joystick(r.stick);
  ++r.drive_messages;
  if (starting || now_s - r.drive_logged_s >= kDriveLogInterval_s) {
    note(now_s, "drive",
         {{"robot", r.status.id},
          {"user", who.user},
          {"turn", m.turn},
          {"forward", m.forward},
          {"messages", r.drive_messages},
          {"browser_t", m.browser_time}});
    r.drive_messages = 0;
    r.drive_logged_s = now_s;
  }
}

json Station::robot_state(const Robot& r, double now_s) const {
  const RobotStatus& s = r.status;
  json j = {{"id", s.id},
            {"driver", r.driver},
            {"session", r.link.has_session()},
            {"link_lost", s.link_lost},
            {"last_heard_s", s.last_heard_s ? json(now_s - *s.last_heard_s) : json(nullptr)},
            {"downlink_rssi_dbm", optional_json(s.downlink_rssi_dbm)},
            {"downlink_snr_db", optional_json(s.downlink_snr_db)},
            {"downlink_lost_of_100", s.downlink_loss.lost()},
            {"forgery_alarm", r.link.forgery_alarm(now_s)},
            {"commands_pending", r.link.commands_pending()},
            {"estop_pending", r.estop_wanted},
            {"drive_frames_sent", r.link.drive_frames_sent()},
            {"stick", r.stick ? json{{"turn", r.stick->turn}, {"forward", r.stick->forward}}
                              : json(nullptr)},
            {"help_active", s.help_active}};
  if (s.telemetry) {
    const auto& t = *s.telemetry;
    j["state"] = robot_state_name(t);
    j["mode"] = radio::to_string(t.mode);
    j["activity"] = radio::to_string(t.activity);
    j["estop_latched"] = t.estop_latched;
    j["pose"] = {{"x", t.x_m}, {"y", t.y_m}, {"yaw", t.yaw_rad}};
    j["coverage_percent"] = t.coverage_percent;
    j["battery_percent"] = t.battery_percent;
    j["battery_v"] = t.battery_v;
    j["uplink_rssi_dbm"] = t.uplink_rssi_dbm;
    j["uplink_snr_db"] = t.uplink_snr_db;
    j["uplink_lost"] = t.uplink_lost;
    j["robot_forgery_alarm"] = t.forgery_alarm;
  } else {
    j["state"] = "unknown";
  }
  json track = json::array();
  for (const auto& p : s.track) track.push_back({p.x_m, p.y_m});
  j["track"] = std::move(track);
  json help = json::array();
  for (const auto& h : s.help)
    help.push_back({{"x", h.request.x_m},
                    {"y", h.request.y_m},
                    {"reason", radio::to_string(h.request.reason)},
                    {"ago_s", now_s - h.t_s}});
  j["help"] = std::move(help);
  j["path"] = r.map.path_json();
  j["map_tiles"] = r.map.size();
  j["map_free_m2"] = optional_json(r.map.free_area_m2());
  return j;
}

std::vector<json> Station::map_updates(std::uint64_t from, std::uint64_t* next,
                                       std::size_t per_message) const {
  std::vector<json> out;
  for (const Robot& r : robots_) {
    const json tiles = r.map.tiles_since(from);
    for (std::size_t i = 0; i < tiles.size(); i += per_message) {
      json chunk = json::array();
      for (std::size_t k = i; k < std::min(tiles.size(), i + per_message); ++k)
        chunk.push_back(tiles[k]);
      out.push_back({{"type", "map_tiles"}, {"robot", r.status.id}, {"tiles", std::move(chunk)}});
    }
  }
  if (next) *next = map_seq_;
  return out;
}

json Station::state(double now_s) const {
  json robots = json::array();
  for (const Robot& r : robots_) robots.push_back(robot_state(r, now_s));
  return {{"type", "state"}, {"station_s", now_s}, {"robots", std::move(robots)}};
}

json Station::link_info() const {
  json j = {{"type", "link"},
            {"radio", config_.lora ? "lora" : "udp"},
            {"drive_interval_s", config_.timing.drive_interval_s},
            {"drive_rate_hz", 1.0 / config_.timing.drive_interval_s},
            {"ack_timeout_s", config_.timing.ack_timeout_s}};
  if (config_.lora) {
    const auto& p = config_.lora->params;
    const std::size_t mic = radio::kLoraMicBytes;
    j["lora"] = {
        {"sf", p.spreading_factor},
        {"bw_khz", p.bandwidth_khz},
        {"drive_frame_ms", radio::airtime_ms(p, radio::frame_size(radio::MessageType::drive, mic))},
        {"telemetry_frame_ms",
         radio::airtime_ms(p, radio::frame_size(radio::MessageType::telemetry, mic))},
        {"drive_share", config_.lora->policy.drive_channel_share},
        {"duty_cycle", config_.lora->policy.duty_cycle}};
  }
  return j;
}

}  // namespace rb5::station
