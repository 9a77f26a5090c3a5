#include "station/robot_status.hpp"

#include <algorithm>

namespace rb5::station {

void LossWindow::accepted(std::uint32_t counter) {
  if (!received_.empty() && counter + span_ < received_.back()) received_.clear();  // new session
  if (received_.empty()) first_ = counter;
  if (std::find(received_.begin(), received_.end(), counter) != received_.end()) return;
  received_.insert(std::upper_bound(received_.begin(), received_.end(), counter), counter);
  first_ = std::min(first_, counter);  // a late frame from before the first one seen
  while (!received_.empty() && received_.front() + span_ <= received_.back()) received_.pop_front();
}

int LossWindow::lost() const {
  if (received_.empty()) return 0;
  const std::uint32_t highest = received_.back();
  const std::uint32_t lowest = std::max(first_, highest >= span_ - 1 ? highest - (span_ - 1) : 0u);
  const std::uint32_t expected = highest - lowest + 1;
  const auto in_window = std::count_if(received_.begin(), received_.end(),
                                       [&](std::uint32_t c) { return c >= lowest; });
  return std::max(0, static_cast<int>(expected) - static_cast<int>(in_window));
}

std::string robot_state_name(const radio::Telemetry& t) {
  using radio::RobotActivity;
  using radio::TeleopMode;
  if (t.estop_latched || t.mode == TeleopMode::emergency_stop) return "e-stop";
  if (t.mode == TeleopMode::hold) return "hold";
  if (t.mode == TeleopMode::manual) return "manual";
  switch (t.activity) {
    case RobotActivity::exploring:
      return "exploring";
    case RobotActivity::recovering:
      return "recovering";
    case RobotActivity::going_to_position:
      return "travelling";
    case RobotActivity::stuck:
      return "stuck";
    case RobotActivity::teleoperated:
      return "manual";
    case RobotActivity::finished:
      return "done";
    case RobotActivity::idle:
      break;
  }
  return "idle";
}

void RobotStatus::add_track_point(double t_s, double x_m, double y_m) {
  if (!track.empty() && track.back().x_m == x_m && track.back().y_m == y_m) return;
  track.push_back({t_s, x_m, y_m});
  if (track.size() <= max_track_points) return;
  // Keep the whole run, coarser: drop every second point (the newest stays).
  std::deque<TrackPoint> thinned;
  for (std::size_t i = track.size() % 2; i < track.size(); i += 2) thinned.push_back(track[i]);
  track = std::move(thinned);
}

}  // namespace rb5::station
