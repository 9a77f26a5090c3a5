// Facing a frontier at the end of an approach (see approach_behaviour.hpp).
#include "explorer/approach_behaviour.hpp"

#include <cmath>

namespace rb5 {

void ApproachBehaviour::start(const Vec2& point_map) {
  point_map_ = point_map;
  status_ = BehaviourStatus::kRunning;
}

WheelCommand ApproachBehaviour::step(const Pose2& pose_map, bool refused) {
  const Vec2 d = point_map_ - pose_map.position();
  const double error = wrap_angle(std::atan2(d.y(), d.x()) - pose_map.yaw_rad);
  if (std::abs(error) > params_.facing_tolerance_rad && !refused) {
    return {0.0, std::copysign(params_.turn_rate_radps, error)};
  }
  status_ = BehaviourStatus::kSucceeded;  // stays so: a later turn only corrects the heading
  return {};
}

}  // namespace rb5
