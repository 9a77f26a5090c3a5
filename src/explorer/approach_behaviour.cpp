// Facing a frontier at the end of an approach (see approach_behaviour.hpp).
#include "explorer/approach_behaviour.hpp"

#include <cmath>

namespace rb5 {

void ApproachBehaviour::start(const Vec2& point_map) {
  point_map_ = point_map;
  status_ = BehaviourStatus::kRunning;
  other_way_ = false;
  given_up_ = false;
  refused_since_s_ = -1.0;
}

WheelCommand ApproachBehaviour::step(const Pose2& pose_map) {
  const Vec2 d = point_map_ - pose_map.position();
  const double error = wrap_angle(std::atan2(d.y(), d.x()) - pose_map.yaw_rad);
  if (std::abs(error) > params_.facing_tolerance_rad && !given_up_) {
    const double sign = (error >= 0.0) != other_way_ ? 1.0 : -1.0;
    return {0.0, sign * params_.turn_rate_radps};
  }
  status_ = BehaviourStatus::kSucceeded;  // stays so: a later turn only corrects the heading
  return {};
}

void ApproachBehaviour::filtered(bool safety_stop, double time_s) {
  if (!safety_stop) {
    refused_since_s_ = -1.0;
    return;
  }
  if (refused_since_s_ < 0.0) refused_since_s_ = time_s;
  if (time_s - refused_since_s_ <= params_.refused_turn_s) return;
  refused_since_s_ = -1.0;
  if (other_way_) {
    given_up_ = true;  // refused both ways: looked as far as it safely can
  } else {
    other_way_ = true;
  }
}

}  // namespace rb5
