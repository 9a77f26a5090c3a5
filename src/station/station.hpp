// The base station's core: one BaseLink per configured robot, what the page shows of each robot
// (robot_status.hpp), who drives which robot, and the event log. Pure: no sockets and no
// threads; the radio adapter (radio_loop.hpp) moves frames, the web server (web_server.hpp)
// moves the page's messages, both under one lock. Time is a parameter (seconds).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <vector>

#include "radio/base_link.hpp"
#include "radio/frame_transport.hpp"
#include "robot/event_log.hpp"
#include "station/client_message.hpp"
#include "station/robot_map.hpp"
#include "station/robot_status.hpp"
#include "station/user_sessions.hpp"

namespace rb5::station {

struct StationRobot {
  std::uint8_t id = 1;
  radio::Key128 key{};
};

/// Commands to one robot waiting for its link at most; more are refused (the e-stop excepted).
/// The link sends one at a time and gives each up after 2.5 s, so 8 is 20 s of backlog at worst.
inline constexpr int kMaxCommandsWaiting = 8;

struct StationCoreConfig {
  std::vector<StationRobot> robots;  ///< at least one, ids unique
  /// Drive interval and ack timeout: radio::lora_link_timing() on LoRa, shorter on Wi-Fi.
  radio::LinkTiming timing;
  std::optional<radio::LoraAirtime> lora;  ///< set on LoRa (dwell limit, duty cycle, MIC 4)
  /// A drive message holds the stick this long; then the station sends zero (the page went
  /// quiet: a closed tab or a lost Wi-Fi must not leave the robot driving). 0.1..5 s.
  double joystick_hold_s = 0.5;
  /// After a release (or the hold running out) zero drive commands go this long, then none
  /// (the robot then holds its zero until its own drive timeout). 0..5 s.
  double release_zero_s = 0.6;
  /// Nothing heard from a robot this long: the link is reported lost. > telemetry interval.
  double link_lost_s = 6.0;
  std::size_t log_keep = 20000;  ///< events kept in memory for the page and the download
};

/// Empty when usable, else what is wrong.
std::string validate(const StationCoreConfig& config);

class Station {
 public:
  /// `log_file` (may be null) gets every event as a JSON line as it happens.
  Station(StationCoreConfig config, std::ostream* log_file,
          radio::NonceSource nonces = radio::random_nonce);

  // --- the radio side (radio_loop.hpp)
  std::size_t robot_count() const { return robots_.size(); }
  std::uint8_t robot_id(std::size_t index) const { return robots_[index].status.id; }
  /// The index of a robot id, or nullopt for an id not configured.
  std::optional<std::size_t> index_of(int robot_id) const;
  /// The next frame robot `index`'s link wants on air now.
  std::optional<std::vector<std::uint8_t>> next_frame(std::size_t index, double now_s);
  struct FrameResult {
    bool authentic = false;
    std::optional<std::vector<std::uint8_t>> reply;
  };
  FrameResult on_frame(std::size_t index, const radio::ReceivedFrame& frame, double now_s);
  /// Timeouts: the joystick hold, link loss, e-stop retries. Once per loop.
  void tick(double now_s);

  // --- the page's side (web_server.hpp)
  /// Acts on one parsed message of `who`; returns the reply to send back (type "result" with
  /// ok true, or "error" with the reason). Rights and the one-driver rule are checked here.
  nlohmann::json handle(const Identity& who, const ClientMessage& message, double now_s);
  /// Everything the page shows, as one JSON object (type "state").
  nlohmann::json state(double now_s) const;
  /// The link budget the page shows: drive rate, airtime per frame (type "link").
  nlohmann::json link_info() const;
  /// A note in the log (logins, refused requests...).
  void note(double now_s, const std::string& event,
            nlohmann::json fields = nlohmann::json::object());
  const robot::EventLog& log() const { return log_; }
  /// Events with sequence number >= `from` (the first event is 0), oldest first, and the next
  /// sequence number. Older ones than the log keeps are gone.
  std::vector<nlohmann::json> events_since(std::size_t from, std::size_t* next) const;
  /// The map tiles stored as update `from` or later, as page messages {"type": "map_tiles",
  /// "robot": id, "tiles": [...]} of at most `per_message` tiles each; `*next` (may be null)
  /// gets the next update number.
  std::vector<nlohmann::json> map_updates(std::uint64_t from, std::uint64_t* next,
                                          std::size_t per_message = 256) const;

  // --- for tests
  const radio::BaseLink& link(std::size_t index) const { return robots_[index].link; }
  const RobotStatus& status(std::size_t index) const { return robots_[index].status; }
  const RobotMap& map(std::size_t index) const { return robots_[index].map; }
  std::string driver(std::size_t index) const { return robots_[index].driver; }
  /// Acknowledged commands handed to robot `index`'s link and not yet acked or given up.
  int commands_waiting(std::size_t index) const { return robots_[index].commands_waiting; }

 private:
  struct Robot {
    explicit Robot(radio::BaseLink base_link) : link(std::move(base_link)) {}
    radio::BaseLink link;
    RobotStatus status;
    RobotMap map;
    std::string driver;  ///< user who took over; empty when nobody drives
    std::optional<radio::DriveCommand> stick;
    double stick_until_s = 0.0;  ///< the stick holds until then (joystick_hold_s)
    double zero_until_s = 0.0;   ///< zero commands until then after a release
    bool estop_wanted = false;   ///< retry the e-stop until acknowledged or reported
    int sessions_seen = 0;       ///< link.stats().sessions at the last look
    int drive_messages = 0;      ///< since the last drive log line
    double drive_logged_s = -1e9;
    /// A new stick value waits for its first drive frame (then `drive_on_air` is logged: the
    /// command latency from the page's input event to the frame leaving for the radio).
    bool stick_changed = false;
    double stick_changed_s = 0.0;
    double stick_browser_t_ms = 0.0;
    /// Commands in the link's queue (sent, not yet acked or given up); capped by
    /// kMaxCommandsWaiting so that a flood cannot queue minutes of stale commands.
    int commands_waiting = 0;
    int estops_waiting = 0;  ///< of those, e-stops (one at a time is enough)
  };
  nlohmann::json fail(const ClientMessage& m, const std::string& error) const;
  nlohmann::json act(Robot& r, const Identity& who, const ClientMessage& m, double now_s);
  void drive(Robot& r, const Identity& who, const ClientMessage& m, double now_s);
  void send(Robot& r, const radio::Message& message, const Identity& who, double now_s);
  void collect(Robot& r, double now_s);
  void note_on_air(Robot& r, const std::vector<std::uint8_t>& frame, double now_s);
  nlohmann::json robot_state(const Robot& r, double now_s) const;

  StationCoreConfig config_;
  std::vector<Robot> robots_;
  robot::EventLog log_;
  std::uint64_t map_seq_ = 0;  ///< the next map update's number
};

}  // namespace rb5::station
