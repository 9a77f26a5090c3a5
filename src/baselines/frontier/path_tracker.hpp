// The local planner under move_base (base_local_planner's TrajectoryPlannerROS, move_base's
// default) reduced to what it does with a global plan: follow it to the goal position within
// `xy_goal_tolerance_m`, then turn in place to the goal heading within `yaw_goal_tolerance_rad`
// (its defaults 0.10 m / 0.05 rad; latch_xy_goal_tolerance false: a robot pushed out of the
// position tolerance drives back). The path is followed as rb5's Travelling mode does (waypoints
// passed within `waypoint_tolerance_m` are dropped, aim at the farthest one within
// `lookahead_m`, rb5's path controller), the goal itself is never dropped. In-place turns run at
// `goal_turn_gain` x the heading error, within [min_in_place_turn_radps, the robot's top rate].
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "control/control_config.hpp"
#include "control/path_controller.hpp"

namespace rb5::baselines {

struct PathTrackerParams {
  double xy_goal_tolerance_m = 0.10;     ///< base_local_planner's default [m], (0, 2]
  double yaw_goal_tolerance_rad = 0.05;  ///< base_local_planner's default [rad], (0, 3.2]
  double waypoint_tolerance_m = 0.4;     ///< [m], (0, 3]
  double lookahead_m = 1.0;              ///< [m], (0, 3]
  double min_in_place_turn_radps = 0.4;  ///< base_local_planner's min_in_place_vel_theta, (0, 5]
  double goal_turn_gain = 2.0;           ///< [1/s], (0, 20]
};

/// Throws std::invalid_argument naming the bad field.
void validate(const PathTrackerParams& params);

struct TrackerStep {
  WheelCommand command;  ///< before the safety check (skid-steer saturated)
  bool reached = false;  ///< at the goal position and heading: move_base's SUCCEEDED
};

class PathTracker {
 public:
  /// Throws std::invalid_argument on a bad configuration.
  PathTracker(const PathTrackerParams& params, const RobotConfig& robot,
              const ControlConfig& control);

  /// A new global plan (cell centres, start to goal) and the goal's heading in the map frame.
  void set_plan(const std::vector<Vec2>& waypoints_map, const Vec2& goal_map, double goal_yaw_rad);
  /// A SLAM correction: the plan and the goal follow it.
  void reanchor(const Pose2& correction);
  const std::vector<Vec2>& plan() const { return plan_; }
  std::size_t next_waypoint() const { return waypoint_; }

  TrackerStep step(const Pose2& pose_map, double dt_s);

 private:
  PathTrackerParams params_;
  RobotConfig robot_;
  ControlConfig control_;
  PathController controller_;
  std::vector<Vec2> plan_;
  Vec2 goal_map_ = Vec2::Zero();
  double goal_yaw_rad_ = 0.0;
  std::size_t waypoint_ = 0;
};

}  // namespace rb5::baselines
