// Travelling along a grid path (see travel_behaviour.hpp).
#include "explorer/travel_behaviour.hpp"

#include "control/path_controller.hpp"
#include "path/path_factory.hpp"

namespace rb5 {

void TravelBehaviour::start(const std::vector<Vec2>& path_map, const Vec2& target_map,
                            bool approach, const Vec2& frontier_map, const Pose2& pose_map,
                            double time_s) {
  path_.assign(path_map.begin(), path_map.end());
  waypoint_ = 0;
  target_map_ = target_map;
  frontier_map_ = frontier_map;
  approach_ = approach;
  failed_ = false;
  face_.start(approach ? frontier_map : target_map);
  progress_map_ = pose_map.position();
  progress_s_ = time_s;
  safety_stopped_since_s_ = -1.0;
}

BehaviourStatus TravelBehaviour::status() const {
  if (failed_) return BehaviourStatus::kFailed;
  if (facing() || path_.empty() || waypoint_ >= path_.size()) return BehaviourStatus::kSucceeded;
  return BehaviourStatus::kRunning;
}

void TravelBehaviour::reanchor(const Pose2& correction) {
  for (Vec2& p : path_) p = correction.to_parent(p);
}

WheelCommand TravelBehaviour::step(const Pose2& pose_map, double time_s, double dt_s,
                                   double obstacle_ahead_m, PathController& controller) {
  const Vec2 p = pose_map.position();
  while (waypoint_ < path_.size() && (path_[waypoint_] - p).norm() < params_.waypoint_tolerance_m) {
    ++waypoint_;
  }
  if ((p - progress_map_).norm() > params_.progress_m) {
    progress_map_ = p;
    progress_s_ = time_s;
  } else if (time_s - progress_s_ > params_.progress_timeout_s && !facing()) {
    // No progress for a while (blocked, or the path runs too close to a wall): give up.
    failed_ = true;
    path_.clear();
    return {};
  }
  if (waypoint_ >= path_.size()) {
    if (approach_ && !facing()) {
      // At the approach cell: look at the frontier before asking for help.
      const bool refused = safety_stopped_since_s_ >= 0.0 &&
                           time_s - safety_stopped_since_s_ > params_.refused_turn_s;
      return face_.step(pose_map, refused);
    }
    return {};
  }
  if (!approach_ && (target_map_ - p).norm() < params_.face_distance_m) {
    // Near enough to see the frontier: face it (the next planning step marks it seen; if it is
    // still a frontier then, it cannot be seen from here and is given up).
    return face_.step(pose_map, false);
  }
  std::size_t aim = waypoint_;
  while (aim + 1 < path_.size() && (path_[aim + 1] - p).norm() <= params_.aim_distance_m) ++aim;
  controller.set_path(make_line(p, path_[aim]), 1.0, params_.k_e);
  return controller.update({pose_map, dt_s, obstacle_ahead_m}).command;
}

void TravelBehaviour::filtered(bool safety_stop, double time_s) {
  if (!safety_stop) {
    safety_stopped_since_s_ = -1.0;
    return;
  }
  if (safety_stopped_since_s_ < 0.0) safety_stopped_since_s_ = time_s;
  if (time_s - safety_stopped_since_s_ > params_.safety_stop_timeout_s) {
    failed_ = true;  // blocked on the way: the explorer tries elsewhere
    path_.clear();
  }
}

}  // namespace rb5
