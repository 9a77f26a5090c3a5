// The robot's end of the link, transport-independent and pure: verifies uplink frames, feeds the
// teleoperation state machine, answers with acks, sends telemetry periodically and help
// requests reliably. The caller moves the frames over a FrameTransport (LoRa or UDP).
#pragma once

#include <optional>
#include <vector>

#include "radio/estop_latch_file.hpp"
#include "radio/frame.hpp"
#include "radio/link_counters.hpp"
#include "radio/reliable_sender.hpp"
#include "radio/teleop_state_machine.hpp"
#include "radio/tx_scheduler.hpp"

namespace rb5::radio {

struct RobotLinkConfig {
  std::uint8_t robot_id = 1;
  TeleopConfig teleop;
  TeleopBootState boot;  ///< the latch as saved before the restart (EstopLatchFile::load())
  double telemetry_interval_s = 2.0;
  ReliableConfig help;  ///< retries of help requests
  /// LoRa: every frame under the dwell limit (checked at construction) and the duty cycle.
  std::optional<LoraAirtime> lora;
};

struct RobotLinkStats {
  int accepted = 0;
  int rejected = 0;
  int rejected_bad_mic = 0;
  int rejected_replay = 0;  ///< replays and too-old counters
  int acks_sent = 0;
  int telemetry_sent = 0;
  int latch_save_failures = 0;  ///< EstopLatchStore::save threw (the latch still holds in memory)
};

class RobotLink {
 public:
  /// Throws std::invalid_argument when a frame cannot stay under the dwell limit. `latch_store`
  /// (may be null; must outlive the link) records every change of the e-stop latch before the
  /// command is acknowledged.
  RobotLink(const Key128& key, RobotLinkConfig config, EstopLatchStore* latch_store = nullptr);

  struct Incoming {
    OpenResult result;                               ///< what the frame was, or why it was rejected
    std::optional<std::vector<std::uint8_t>> reply;  ///< an ack to send back
  };
  /// One frame from the radio. A rejected frame changes nothing (and gets no reply).
  Incoming on_frame(std::span<const std::uint8_t> frame, double now_s,
                    std::optional<int> rssi_dbm = {}, std::optional<int> snr_db = {});
  void request_help(const HelpRequest& request) { help_.enqueue(request); }
  /// The next frame to send now, if any: a delayed ack, a help request (retry), else telemetry
  /// when due; nothing while the duty cycle forbids.
  /// `status` is the explorer's part of the telemetry; the link fills mode and link statistics.
  std::optional<std::vector<std::uint8_t>> next_frame(double now_s, Telemetry status);
  /// Once per tick.
  const TeleopOutput& update(double now_s) { return teleop_.update(now_s); }

  const TeleopOutput& output() const { return teleop_.output(); }
  TeleopStateMachine& teleop() { return teleop_; }
  const RobotLinkStats& stats() const { return stats_; }
  /// Counter state to persist (link_counters.hpp) so that a restart neither reuses counters nor
  /// loses the receive window.
  LinkCounters counters() const { return {sealer_.next_counter(), opener_.window()}; }
  void restore_counters(const LinkCounters& saved);
  std::vector<DeliveryReport> take_help_reports();

 private:
  bool may_send(double now_s, MessageType type) const;
  void sending(double now_s, MessageType type);
  RobotLinkConfig config_;
  EstopLatchStore* latch_store_;
  std::optional<TxScheduler> scheduler_;
  std::vector<std::vector<std::uint8_t>> pending_acks_;
  FrameOpener opener_;
  FrameSealer sealer_;
  TeleopStateMachine teleop_;
  ReliableSender help_;
  std::vector<DeliveryReport> help_reports_;
  double next_telemetry_s_ = 0.0;
  int last_rssi_dbm_ = 0;
  int last_snr_db_ = 0;
  RobotLinkStats stats_;
};

}  // namespace rb5::radio
