// The robot's end of the link, transport-independent and pure: joins a session at start-up
// (session.hpp), verifies uplink frames, feeds the teleoperation state machine, answers with
// acks, sends telemetry periodically and help requests reliably. The caller moves the frames
// over a FrameTransport (LoRa or UDP).
#pragma once

#include <optional>
#include <vector>

#include "radio/estop_latch_file.hpp"
#include "radio/forgery_guard.hpp"
#include "radio/frame.hpp"
#include "radio/link_security.hpp"
#include "radio/reliable_sender.hpp"
#include "radio/session.hpp"
#include "radio/teleop_state_machine.hpp"
#include "radio/tx_scheduler.hpp"

namespace rb5::radio {

struct RobotLinkConfig {
  std::uint8_t robot_id = 1;
  TeleopConfig teleop;
  TeleopBootState boot;  ///< the latch as saved before the restart (EstopLatchFile::load())
  double telemetry_interval_s = 2.0;
  ReliableConfig help;  ///< retries of help requests
  LinkSecurityConfig security;
  /// LoRa: every frame under the dwell limit (checked at construction) and the duty cycle.
  std::optional<LoraAirtime> lora;
  /// quiet(): this many telemetry frames in a row without an authentic frame back [1 .. 100].
  /// Counted in frames, not seconds, so a telemetry period stretched by the duty cycle cannot
  /// raise it (3 at the default 2 s period: an outage shows after about 6 s).
  int quiet_after_telemetry = 3;
};

struct RobotLinkStats {
  int accepted = 0;
  int rejected = 0;
  int rejected_bad_mic = 0;
  int rejected_replay = 0;  ///< replays and too-old counters
  int rejected_rate_limited = 0;
  int rejected_counter_jump = 0;
  int acks_sent = 0;
  int telemetry_sent = 0;
  int join_requests_sent = 0;
  int sessions = 0;              ///< sessions joined since start
  int latch_save_failures = 0;   ///< EstopLatchStore::save threw (the latch still holds in memory)
  int telemetry_acks_heard = 0;  ///< the base station's keep-alive (BaseLinkConfig::ack_telemetry)
};

class RobotLink {
 public:
  /// `root_key`: the key file's key. Throws std::invalid_argument on a bad configuration or when
  /// a frame cannot stay under the dwell limit. `latch_store` (may be null; must outlive the link)
  /// records every change of the e-stop latch before the command is acknowledged. The link
  /// starts joining at once (its first frame is a join request).
  RobotLink(const Key128& root_key, RobotLinkConfig config, EstopLatchStore* latch_store = nullptr,
            NonceSource nonces = random_nonce);

  struct Incoming {
    OpenResult result;                               ///< what the frame was, or why it was rejected
    std::optional<std::vector<std::uint8_t>> reply;  ///< an ack to send back
  };
  /// One frame from the radio. A rejected frame changes nothing (and gets no reply).
  Incoming on_frame(std::span<const std::uint8_t> frame, double now_s,
                    std::optional<int> rssi_dbm = {}, std::optional<int> snr_db = {});
  void request_help(const HelpRequest& request) { help_.enqueue(request); }
  /// The next frame to send now, if any: a join request while joining, a delayed ack, a help
  /// request (retry), else telemetry when due; nothing while the duty cycle forbids.
  /// `status` is the explorer's part of the telemetry; the link fills mode and link statistics.
  std::optional<std::vector<std::uint8_t>> next_frame(double now_s, Telemetry status);
  /// A map message (map_tile, path_preview) sealed now for the base station's map, or nullopt
  /// (no session, another type, or the air does not allow it now). The lowest priority: call it
  /// only when next_frame() gave nothing. Not acknowledged, not retried.
  std::optional<std::vector<std::uint8_t>> map_frame(double now_s, const Message& message);
  /// Once per tick.
  const TeleopOutput& update(double now_s) { return teleop_.update(now_s); }

  const TeleopOutput& output() const { return teleop_.output(); }
  TeleopStateMachine& teleop() { return teleop_; }
  const TeleopStateMachine& teleop() const { return teleop_; }
  const RobotLinkStats& stats() const { return stats_; }
  bool has_session() const { return session_.has_value(); }
  bool joining() const { return join_nonce_.has_value(); }
  bool forgery_alarm(double now_s) const { return guard_.alarm(now_s); }
  /// The link is quiet: the last quiet_after_telemetry telemetry frames got no authentic frame
  /// back, and the base station has acknowledged telemetry before (one that never does, or no
  /// session yet, raises nothing). In autonomy nothing else shows a lost link.
  bool quiet() const {
    return stats_.telemetry_acks_heard > 0 &&
           unanswered_telemetry_ >= config_.quiet_after_telemetry;
  }
  /// Telemetry frames sent since the last authentic frame heard.
  int unanswered_telemetry() const { return unanswered_telemetry_; }
  std::size_t mic_bytes() const { return mic_bytes_; }
  std::vector<DeliveryReport> take_help_reports();

 private:
  struct Session {
    FrameOpener opener;
    FrameSealer sealer;
  };
  bool may_send(double now_s, MessageType type) const;
  /// Whether the robot's own frames (telemetry, help requests) may start now: half duplex.
  bool in_turn(double now_s) const;
  void sending(double now_s, MessageType type);
  void start_join();
  Incoming on_join_frame(std::span<const std::uint8_t> frame, const FrameHeader& header,
                         double now_s);
  Incoming reject(std::span<const std::uint8_t> frame, RejectReason reason, std::string error,
                  double now_s);
  void on_latch_change(bool was_latched);
  std::optional<std::vector<std::uint8_t>> seal(const Message& message,
                                                std::uint32_t* counter = nullptr);

  Key128 root_key_;
  Key128 join_key_;
  RobotLinkConfig config_;
  std::size_t mic_bytes_;
  EstopLatchStore* latch_store_;
  NonceSource nonces_;
  std::optional<TxScheduler> scheduler_;
  std::optional<Session> session_;
  std::optional<std::uint64_t> join_nonce_;  ///< the join in progress
  double next_join_s_ = -1e300;              ///< next join request (at once after start)
  double earliest_rejoin_s_ = -1e300;        ///< rejoin requests honoured no faster than this
  std::uint64_t jitter_state_ = 0;           ///< xorshift64 for the join retry spread
  std::vector<std::vector<std::uint8_t>> pending_acks_;
  ForgeryGuard guard_;
  TeleopStateMachine teleop_;
  ReliableSender help_;
  std::vector<DeliveryReport> help_reports_;
  double next_telemetry_s_ = 0.0;
  double last_heard_s_ = -1e300;    ///< the last frame from the base station (any)
  double base_stream_gap_s_ = 0.0;  ///< see in_turn()
  int unanswered_telemetry_ = 0;    ///< see quiet()
  std::optional<std::uint16_t> last_telemetry_counter_low_;  ///< to know its ack
  int last_rssi_dbm_ = 0;
  int last_snr_db_ = 0;
  RobotLinkStats stats_;
};

}  // namespace rb5::radio
