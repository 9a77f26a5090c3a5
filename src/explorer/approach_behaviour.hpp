// The last part of approaching a frontier: turn in place to face it from where the robot stands
// (the camera sees the floor only from about 0.5 m ahead of it, so the frontier is looked at, not
// driven onto). Succeeded when the heading error is under `facing_tolerance_rad`. A turn the
// safety filter refuses for `refused_turn_s` is tried the other way round; refused that way too,
// the look ends (succeeded: the robot has looked as far as it safely can).
#pragma once

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/behaviour_status.hpp"

namespace rb5 {

struct ApproachParams {
  double turn_rate_radps = 0.5;       ///< explorer.recovery_turn_rate_radps
  double facing_tolerance_rad = 0.3;  ///< explorer.facing_tolerance_rad
  double refused_turn_s = 1.0;        ///< explorer.approach_refused_turn_s
};

class ApproachBehaviour {
 public:
  explicit ApproachBehaviour(const ApproachParams& params) : params_(params) {}

  /// Starts facing `point_map`.
  void start(const Vec2& point_map);
  /// One control tick: the wanted turn (zero when facing or given up).
  WheelCommand step(const Pose2& pose_map);
  /// After the safety filter: whether it cut this tick's command.
  void filtered(bool safety_stop, double time_s);
  BehaviourStatus status() const { return status_; }
  const Vec2& point_map() const { return point_map_; }

 private:
  ApproachParams params_;
  Vec2 point_map_ = Vec2::Zero();
  BehaviourStatus status_ = BehaviourStatus::kRunning;
  bool other_way_ = false;  // turning the long way round (the short way was refused)
  bool given_up_ = false;   // refused both ways
  double refused_since_s_ = -1.0;
};

}  // namespace rb5
