// Recovery: turn in place, back off (see recover_behaviour.hpp).
#include "explorer/recover_behaviour.hpp"

namespace rb5 {

const char* to_string(BehaviourStatus s) {
  switch (s) {
    case BehaviourStatus::kRunning:
      return "running";
    case BehaviourStatus::kSucceeded:
      return "succeeded";
    case BehaviourStatus::kFailed:
      return "failed";
  }
  return "?";
}

void RecoverBehaviour::start(double turn_sign) {
  phase_ = Phase::kTurn;
  status_ = BehaviourStatus::kRunning;
  turned_rad_ = 0.0;
  turn_sign_ = turn_sign >= 0.0 ? 1.0 : -1.0;
  backed_off_ = false;
}

void RecoverBehaviour::finish(BehaviourStatus status) {
  phase_ = Phase::kFinished;
  status_ = status;
}

WheelCommand RecoverBehaviour::step(const Pose2& pose_map, double turned_rad) {
  WheelCommand cmd;
  if (phase_ == Phase::kTurn) {
    turned_rad_ += turned_rad;
    cmd = {0.0, turn_sign_ * params_.turn_rate_radps};
    if (turned_rad_ >= params_.turn_rad) {
      if (backed_off_) {
        finish(BehaviourStatus::kSucceeded);
      } else {
        phase_ = Phase::kBackoff;
      }
      backoff_start_ = pose_map.position();
    }
  }
  if (phase_ == Phase::kBackoff) {
    cmd = {-params_.backoff_speed_mps, 0.0};
    if ((pose_map.position() - backoff_start_).norm() >= params_.backoff_m) {
      backed_off_ = true;  // turn (again) from here unless the look-around is complete
      if (turned_rad_ >= params_.turn_rad) {
        finish(BehaviourStatus::kSucceeded);
      } else {
        phase_ = Phase::kTurn;
      }
    }
  }
  if (phase_ == Phase::kFinished) cmd = {};
  return cmd;
}

void RecoverBehaviour::refused(const Pose2& pose_map) {
  // Cannot turn here safely: back off first; cannot back off either: recovery is over.
  if (phase_ == Phase::kTurn && !backed_off_) {
    phase_ = Phase::kBackoff;
    backoff_start_ = pose_map.position();
  } else {
    finish(BehaviourStatus::kFailed);
  }
}

}  // namespace rb5
