// What the page shows of one robot, built from the frames the base station accepted: the last
// telemetry, when it was last heard, link quality (the robot's uplink RSSI/SNR/losses from its
// telemetry, and this station's downlink RSSI/SNR and frames lost of the last 100), the track of
// reported positions and the places it asked for help. Pure plain data.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "radio/messages.hpp"

namespace rb5::station {

/// Frames lost among the last `span` counters of the robot's downlink (gaps in the counters of
/// accepted frames). A counter far below the highest (a new session) starts over.
class LossWindow {
 public:
  LossWindow() = default;
  explicit LossWindow(std::uint32_t span) : span_(span) {}
  void accepted(std::uint32_t counter);
  void reset() { received_.clear(); }
  /// Counters missing in the window (those before the first frame seen do not count).
  int lost() const;
  int seen() const { return static_cast<int>(received_.size()); }

 private:
  std::uint32_t span_ = 100;
  std::deque<std::uint32_t> received_;  ///< sorted, within span_ of the highest
  std::uint32_t first_ = 0;             ///< the first counter of this run
};

/// The page's words for what a robot is doing: exploring / recovering / travelling / stuck /
/// manual / hold / e-stop / done (idle before the first telemetry: "unknown").
std::string robot_state_name(const radio::Telemetry& t);

struct TrackPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct HelpPlace {
  double t_s = 0.0;
  radio::HelpRequest request;
};

struct RobotStatus {
  std::uint8_t id = 0;
  std::optional<radio::Telemetry> telemetry;
  std::optional<double> last_heard_s;
  std::optional<int> downlink_rssi_dbm;  ///< LoRa: this station's receive of the robot
  std::optional<int> downlink_snr_db;
  LossWindow downlink_loss;
  bool link_lost = false;  ///< nothing heard for StationConfig::link_lost_s
  std::deque<TrackPoint> track;
  std::deque<HelpPlace> help;
  bool help_active = false;            ///< a help request not yet answered by a person
  std::size_t max_track_points = 800;  ///< beyond this the track is thinned to half

  void add_track_point(double t_s, double x_m, double y_m);
};

}  // namespace rb5::station
