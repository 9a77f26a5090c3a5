// The base station's end of the link, transport-independent and pure: drive commands at the
// rate the air time allows while a joystick is held, acknowledged commands (mode, position, hand
// back, e-stop release) delivered in order with retries, telemetry and help requests received
// and acknowledged.
#pragma once

#include <optional>
#include <vector>

#include "radio/frame.hpp"
#include "radio/link_counters.hpp"
#include "radio/reliable_sender.hpp"
#include "radio/tx_scheduler.hpp"

namespace rb5::radio {

struct BaseLinkConfig {
  std::uint8_t robot_id = 1;
  LinkTiming timing;  ///< lora_link_timing() for LoRa; shorter for Wi-Fi
  int max_attempts = 16;
  /// Keep below the robot's link timeout (TeleopConfig::link_timeout_s, 3 s): see
  /// ReliableConfig::max_age_s.
  double command_lifetime_s = 2.5;
  /// LoRa: every frame under the dwell limit (checked at construction) and the duty cycle.
  std::optional<LoraAirtime> lora;
};

class BaseLink {
 public:
  /// Throws std::invalid_argument when a frame cannot stay under the dwell limit.
  BaseLink(const Key128& key, BaseLinkConfig config);

  /// The joystick: nullopt when released (no drive frames are sent then).
  void set_joystick(std::optional<DriveCommand> drive) { joystick_ = drive; }
  /// Mode, position, hand back or e-stop release (drive commands go through set_joystick).
  void send_command(const Message& message) { commands_.enqueue(message); }

  /// The next frame to send now, if any: acknowledged commands first, then the drive command.
  std::optional<std::vector<std::uint8_t>> next_frame(double now_s);

  struct Incoming {
    OpenResult result;
    std::optional<std::vector<std::uint8_t>> reply;  ///< ack of a help request
  };
  Incoming on_frame(std::span<const std::uint8_t> frame, double now_s);

  /// Completed or abandoned commands since the last call.
  std::vector<DeliveryReport> take_reports();
  std::vector<HelpRequest> take_help_requests();
  const std::optional<Telemetry>& telemetry() const { return telemetry_; }
  bool commands_pending() const { return !commands_.idle(); }
  int drive_frames_sent() const { return drive_frames_sent_; }
  /// Counter state to persist (link_counters.hpp) so that a restart neither reuses counters nor
  /// loses the receive window.
  LinkCounters counters() const { return {sealer_.next_counter(), opener_.window()}; }
  void restore_counters(const LinkCounters& saved);

 private:
  BaseLinkConfig config_;
  FrameOpener opener_;
  FrameSealer sealer_;
  ReliableSender commands_;
  bool may_send(double now_s, MessageType type) const;
  void sending(double now_s, MessageType type);
  std::optional<TxScheduler> scheduler_;
  std::vector<std::vector<std::uint8_t>> pending_acks_;
  std::optional<DriveCommand> joystick_;
  double next_drive_s_ = 0.0;
  int drive_frames_sent_ = 0;
  std::vector<DeliveryReport> reports_;
  std::vector<HelpRequest> help_;
  std::optional<Telemetry> telemetry_;
};

}  // namespace rb5::radio
