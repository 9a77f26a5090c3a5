// Recovery before asking for help (Recovering): turn in place up to `turn_rad` looking for a
// way, then back off `backoff_m`, then (the explorer) head for the nearest remembered frontier.
// A turn the safety filter refuses backs off at once; a refused back-off ends the recovery.
//
// step() once per control tick gives the wanted command; refused() tells it the safety filter
// cut that command. Succeeded: turned and backed off as meant. Failed: the filter refused it.
#pragma once

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/behaviour_status.hpp"

namespace rb5 {

struct RecoverParams {
  double turn_rate_radps = 0.5;  ///< explorer.recovery_turn_rate_radps
  double turn_rad = 6.2832;      ///< explorer.recovery_turn_rad
  double backoff_m = 0.4;        ///< explorer.recovery_backoff_m
  double backoff_speed_mps = 0.15;
};

class RecoverBehaviour {
 public:
  explicit RecoverBehaviour(const RecoverParams& params) : params_(params) {}

  /// Starts turning towards `turn_sign` (+1 left, -1 right).
  void start(double turn_sign);
  /// One control tick at `pose_map`; `turned_rad` is the yaw turned since the previous tick.
  WheelCommand step(const Pose2& pose_map, double turned_rad);
  /// The safety filter refused this tick's command at `pose_map`.
  void refused(const Pose2& pose_map);
  BehaviourStatus status() const { return status_; }

 private:
  enum class Phase { kTurn, kBackoff, kFinished };
  void finish(BehaviourStatus status);

  RecoverParams params_;
  Phase phase_ = Phase::kFinished;
  BehaviourStatus status_ = BehaviourStatus::kSucceeded;
  double turned_rad_ = 0.0;
  double turn_sign_ = 1.0;
  bool backed_off_ = false;
  Vec2 backoff_start_ = Vec2::Zero();
};

}  // namespace rb5
