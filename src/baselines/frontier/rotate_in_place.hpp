// A full turn in place, as move_base's rotate_recovery does it: counter-clockwise at
// rotate_recovery's speed profile (sqrt(2 acc_lim_th x angle left) within [min, max] rotational
// velocity, the robot's top rate capping it) until the turn is complete less a tolerance; it ends
// early when the safety check refuses the turn (rotate_recovery stops when the footprint would
// hit an obstacle along the turn). Also the `frontier-spin` variant's look around at each goal.
#pragma once

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/explored_grid.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5::baselines {

struct RotateParams {
  double tolerance_rad = 0.10;  ///< rotate_recovery's yaw_goal_tolerance default [rad], [0, 1]
  double max_rate_radps = 1.0;  ///< rotate_recovery's max_rotational_vel default, (0, 5]
  double min_rate_radps = 0.4;  ///< rotate_recovery's min_in_place_rotational_vel, (0, max]
  double accel_radps2 = 3.2;    ///< rotate_recovery's acc_lim_th default, (0, 50]
};

/// Throws std::invalid_argument naming the bad field.
void validate(const RotateParams& params);

class RotateInPlace {
 public:
  enum class Status { kRunning, kDone, kRefused };

  /// `top_rate_radps`: the robot's top turn rate (caps max_rate_radps).
  RotateInPlace(const RotateParams& params, double top_rate_radps);

  void start(const Pose2& pose_map);
  bool running() const { return running_; }
  double turned_rad() const { return turned_rad_; }
  /// One control tick: the command (already through the safety check) and whether it goes on.
  Status step(const Pose2& pose_map, FootprintSafety& safety, const ExploredGrid& map,
              WheelCommand& command);

 private:
  RotateParams params_;
  double top_rate_radps_;
  bool running_ = false;
  double turned_rad_ = 0.0;
  double last_yaw_rad_ = 0.0;
};

}  // namespace rb5::baselines
