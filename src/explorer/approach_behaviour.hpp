// The last part of approaching a frontier: turn in place to face it from where the robot stands
// (the camera sees the floor only from about 0.5 m ahead of it, so the frontier is looked at, not
// driven onto). Succeeded when the heading error is under `facing_tolerance_rad`, or when the
// caller says the safety filter has refused the turn long enough (the look ends there).
#pragma once

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/behaviour_status.hpp"

namespace rb5 {

struct ApproachParams {
  double turn_rate_radps = 0.5;       ///< explorer.recovery_turn_rate_radps
  double facing_tolerance_rad = 0.3;  ///< explorer.facing_tolerance_rad
};

class ApproachBehaviour {
 public:
  explicit ApproachBehaviour(const ApproachParams& params) : params_(params) {}

  /// Starts facing `point_map`.
  void start(const Vec2& point_map);
  /// One control tick; `refused` = the safety filter has held the turn too long: give up facing.
  WheelCommand step(const Pose2& pose_map, bool refused);
  BehaviourStatus status() const { return status_; }
  const Vec2& point_map() const { return point_map_; }

 private:
  ApproachParams params_;
  Vec2 point_map_ = Vec2::Zero();
  BehaviourStatus status_ = BehaviourStatus::kRunning;
};

}  // namespace rb5
