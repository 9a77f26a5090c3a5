// Travelling to a remembered frontier along a grid path (map frame): pure pursuit, dropping
// waypoints within `waypoint_tolerance_m` and aiming at the farthest one within
// `aim_distance_m`, tracked as the guiding field of the line from the robot to it. Within
// `face_distance_m` of the frontier it faces it (ApproachBehaviour) instead of driving onto it;
// in approach mode (a frontier the robot cannot reach) it follows the path to the approach cell
// and faces the frontier from there (a turn the safety filter holds for `refused_turn_s` ends
// the look).
//
// Succeeded: arrived (path done, or facing the frontier). Failed: no `progress_m` of progress
// for `progress_timeout_s`, or the safety filter stopped it for `safety_stop_timeout_s` (the
// explorer gives that frontier up).
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/approach_behaviour.hpp"
#include "explorer/behaviour_status.hpp"

namespace rb5 {

class PathController;

struct TravelParams {
  double waypoint_tolerance_m = 0.4;    ///< explorer.travel_waypoint_tolerance_m
  double aim_distance_m = 1.0;          ///< explorer.travel_aim_distance_m
  double face_distance_m = 2.0;         ///< explorer.travel_face_distance_m
  double progress_m = 0.3;              ///< explorer.travel_progress_m
  double progress_timeout_s = 15.0;     ///< explorer.travel_progress_timeout_s
  double safety_stop_timeout_s = 10.0;  ///< explorer.travel_safety_stop_timeout_s
  double refused_turn_s = 1.0;          ///< explorer.approach_refused_turn_s
  double k_e = 0.4;                     ///< control.k_e_sharp
  ApproachParams face;
};

class TravelBehaviour {
 public:
  explicit TravelBehaviour(const TravelParams& params) : params_(params), face_(params.face) {}

  /// Follows `path_map` to `target_map`; with `approach`, faces `frontier_map` at the path's end.
  void start(const std::vector<Vec2>& path_map, const Vec2& target_map, bool approach,
             const Vec2& frontier_map, const Pose2& pose_map, double time_s);
  /// One control tick: the wanted command (before the safety filter), tracking with `controller`.
  WheelCommand step(const Pose2& pose_map, double time_s, double dt_s, double obstacle_ahead_m,
                    PathController& controller);
  /// After the safety filter: whether it cut this tick's command.
  void filtered(bool safety_stop, double time_s);
  /// Drops the path (the trip is over).
  void stop() { path_.clear(); }
  /// A SLAM correction: the path follows it.
  void reanchor(const Pose2& correction);

  BehaviourStatus status() const;
  bool facing() const { return face_.status() == BehaviourStatus::kSucceeded; }
  bool approaching() const { return approach_; }
  const Vec2& target_map() const { return target_map_; }
  const Vec2& frontier_map() const { return frontier_map_; }
  const std::vector<Vec2>& path_map() const { return path_; }

 private:
  TravelParams params_;
  ApproachBehaviour face_;
  std::vector<Vec2> path_;
  std::size_t waypoint_ = 0;
  Vec2 target_map_ = Vec2::Zero();
  Vec2 frontier_map_ = Vec2::Zero();
  bool approach_ = false;
  bool failed_ = false;
  Vec2 progress_map_ = Vec2::Zero();  // where the robot was when it last made progress
  double progress_s_ = 0.0;
  double safety_stopped_since_s_ = -1.0;
};

}  // namespace rb5
