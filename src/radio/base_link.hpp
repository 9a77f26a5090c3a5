// The base station's end of the link, transport-independent and pure: answers the robot's join
// (session.hpp), drive commands at the rate the air time allows while a joystick is held,
// acknowledged commands (mode, position, hand back, e-stop release) delivered in order with
// retries, telemetry and help requests received and acknowledged.
#pragma once

#include <optional>
#include <vector>

#include "radio/forgery_guard.hpp"
#include "radio/frame.hpp"
#include "radio/link_security.hpp"
#include "radio/reliable_sender.hpp"
#include "radio/session.hpp"
#include "radio/tx_scheduler.hpp"

namespace rb5::radio {

struct BaseLinkConfig {
  std::uint8_t robot_id = 1;
  LinkTiming timing;  ///< lora_link_timing() for LoRa; shorter for Wi-Fi
  int max_attempts = 16;
  /// Keep below the robot's link timeout (TeleopConfig::link_timeout_s, 3 s): see
  /// ReliableConfig::max_age_s.
  double command_lifetime_s = 2.5;
  LinkSecurityConfig security;
  /// LoRa: every frame under the dwell limit (checked at construction) and the duty cycle.
  std::optional<LoraAirtime> lora;
  /// Acknowledge each telemetry frame heard when nothing else goes to the robot (no command on
  /// its way, no joystick held) and the air allows it now: a robot exploring on its own then
  /// hears the base station every telemetry period and can tell a lost link
  /// (RobotLink::quiet()). False: silent while the robot explores (the robot raises no alarm).
  bool ack_telemetry = true;
};

struct BaseLinkStats {
  int accepted = 0;
  int rejected = 0;
  int rejected_bad_mic = 0;
  int rejected_rate_limited = 0;
  int join_accepts_sent = 0;
  int rejoins_sent = 0;
  int sessions = 0;  ///< sessions confirmed (the robot's first frame in them arrived)
  int telemetry_acks_sent = 0;
};

class BaseLink {
 public:
  /// `root_key`: the key file's key. Throws std::invalid_argument on a bad configuration or when
  /// a frame cannot stay under the dwell limit.
  BaseLink(const Key128& root_key, BaseLinkConfig config, NonceSource nonces = random_nonce);

  /// The joystick: nullopt when released (no drive frames are sent then).
  void set_joystick(std::optional<DriveCommand> drive) { joystick_ = drive; }
  /// Mode, position, hand back or e-stop release (drive commands go through set_joystick).
  /// Waits while there is no session.
  void send_command(const Message& message) { commands_.enqueue(message); }

  /// The next frame to send now, if any: acks, then a rejoin request while there is no session,
  /// acknowledged commands, then the drive command.
  std::optional<std::vector<std::uint8_t>> next_frame(double now_s);

  struct Incoming {
    OpenResult result;
    std::optional<std::vector<std::uint8_t>> reply;  ///< join accept, or ack of a help request
  };
  Incoming on_frame(std::span<const std::uint8_t> frame, double now_s);

  /// Completed or abandoned commands since the last call.
  std::vector<DeliveryReport> take_reports();
  std::vector<HelpRequest> take_help_requests();
  const std::optional<Telemetry>& telemetry() const { return telemetry_; }
  bool commands_pending() const { return !commands_.idle(); }
  int drive_frames_sent() const { return drive_frames_sent_; }
  /// A session the robot has confirmed (its first frame under the new key arrived).
  bool has_session() const { return current_.has_value(); }
  /// Downlink frames failed authentication recently (the robot reports its own in telemetry).
  bool forgery_alarm(double now_s) const { return guard_.alarm(now_s); }
  const BaseLinkStats& stats() const { return stats_; }
  std::size_t mic_bytes() const { return mic_bytes_; }

 private:
  struct Session {
    std::uint64_t robot_nonce = 0;
    FrameOpener opener;
    FrameSealer sealer;
    std::vector<std::uint8_t> accept;  ///< the join accept, sent again if the request repeats
  };
  bool may_send(double now_s, MessageType type) const;
  void sending(double now_s, MessageType type);
  Incoming on_join_request(std::span<const std::uint8_t> frame, double now_s);
  Incoming reject(RejectReason reason, std::string error, double now_s);
  void queue_reply(Incoming& in, std::vector<std::uint8_t> frame, MessageType type, double now_s);

  Key128 root_key_;
  Key128 join_key_;
  BaseLinkConfig config_;
  std::size_t mic_bytes_;
  NonceSource nonces_;
  ForgeryGuard guard_;
  ReliableSender commands_;
  std::optional<TxScheduler> scheduler_;
  /// current_: confirmed; pending_: accepted a join, not yet heard from the robot under it. A
  /// replayed join request only replaces pending_, so it cannot cut the working session.
  std::optional<Session> current_;
  std::optional<Session> pending_;
  bool rejoin_wanted_ = false;  ///< the robot's counter jumped: ask for a new session
  double next_rejoin_s_ = 0.0;
  double pending_since_s_ = 0.0;  ///< when pending_'s join accept was last sent
  std::vector<std::vector<std::uint8_t>> pending_acks_;
  std::optional<DriveCommand> joystick_;
  double next_drive_s_ = 0.0;
  int drive_frames_sent_ = 0;
  std::vector<DeliveryReport> reports_;
  std::vector<HelpRequest> help_;
  std::optional<Telemetry> telemetry_;
  BaseLinkStats stats_;
};

}  // namespace rb5::radio
