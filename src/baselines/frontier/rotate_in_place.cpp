#include "baselines/frontier/rotate_in_place.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5::baselines {

void validate(const RotateParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("frontier planner: " + what);
  };
  if (!(p.tolerance_rad >= 0.0 && p.tolerance_rad <= 1.0))
    bad("rotate tolerance_rad must be in [0, 1] rad");
  if (!(p.max_rate_radps > 0.0 && p.max_rate_radps <= 5.0))
    bad("rotate max_rate_radps must be in (0, 5] rad/s");
  if (!(p.min_rate_radps > 0.0 && p.min_rate_radps <= p.max_rate_radps))
    bad("rotate min_rate_radps must be in (0, max_rate_radps] rad/s");
  if (!(p.accel_radps2 > 0.0 && p.accel_radps2 <= 50.0))
    bad("rotate accel_radps2 must be in (0, 50] rad/s^2");
}

RotateInPlace::RotateInPlace(const RotateParams& params, double top_rate_radps)
    : params_(params), top_rate_radps_(top_rate_radps) {
  validate(params_);
  if (!(top_rate_radps_ > 0.0)) {
    throw std::invalid_argument("frontier planner: the robot's top turn rate must be > 0");
  }
}

void RotateInPlace::start(const Pose2& pose_map) {
  running_ = true;
  turned_rad_ = 0.0;
  last_yaw_rad_ = pose_map.yaw_rad;
}

RotateInPlace::Status RotateInPlace::step(const Pose2& pose_map, FootprintSafety& safety,
                                          const ExploredGrid& map, WheelCommand& command) {
  command = {};
  if (!running_) return Status::kDone;
  // Counter-clockwise: only forward turning counts (a backward slip is not progress).
  turned_rad_ += std::max(0.0, wrap_angle(pose_map.yaw_rad - last_yaw_rad_));
  last_yaw_rad_ = pose_map.yaw_rad;
  const double left = 2.0 * M_PI - turned_rad_;
  if (left <= params_.tolerance_rad) {
    running_ = false;
    return Status::kDone;
  }
  const double top = std::min(params_.max_rate_radps, top_rate_radps_);
  const double rate = std::clamp(std::sqrt(2.0 * params_.accel_radps2 * left),
                                 std::min(params_.min_rate_radps, top), top);
  safety.gather(pose_map, map);
  const SafetyVerdict safe = safety.filter(WheelCommand{0.0, rate}, pose_map, true);
  if (std::abs(safe.command.angular_radps) < 0.05) {
    running_ = false;  // the turn would hit something
    return Status::kRefused;
  }
  command = safe.command;
  return Status::kRunning;
}

}  // namespace rb5::baselines
