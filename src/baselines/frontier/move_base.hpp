// move_base (ros-planning/navigation, its defaults) as explore_lite drives it: one goal at a
// time, a global plan on the SLAM map (grid_path_planner.hpp, navfn's defaults), the local
// planner following it (path_tracker.hpp) through rb5's safety check, and move_base's state
// machine with its default recovery behaviours:
//  - PLANNING: a plan is tried on every map update; none for `planner_patience_s` (5 s) since
//    the goal came (or the last recovery) -> CLEARING;
//  - CONTROLLING: the tracker's command through the safety check. A command the check cuts to
//    standing still is "no valid control": the goal is re-planned at once, and after
//    `controller_patience_s` (15 s) without a valid control -> CLEARING. A plan that a newly seen
//    obstacle blocks is re-planned (the local planner finds no trajectory along it);
//  - CLEARING runs the next default recovery: conservative_reset, rotate_recovery,
//    aggressive_reset, rotate_recovery. The resets clear the obstacle layer of the costmaps; our
//    global costmap is the SLAM map alone (explore.launch's setup), so they change nothing.
//    rotate_recovery turns in place a full turn (less rotate_tolerance_rad) and stops early when
//    the safety check refuses the turn (it checks the footprint along the turn as well). After
//    each one: PLANNING again. All four run -> ABORTED. A valid plan (after a planning failure)
//    or a valid control (after a control failure) starts the list over; so does a new goal.
// A goal sent during a recovery waits for it to end (move_base runs recoveries in its control
// loop, which handles a new goal only after them).
#pragma once

#include <optional>
#include <vector>

#include "baselines/frontier/grid_path_planner.hpp"
#include "baselines/frontier/path_tracker.hpp"
#include "baselines/frontier/rotate_in_place.hpp"
#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "control/control_config.hpp"
#include "explorer/explored_grid.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5::baselines {

struct MoveBaseParams {
  /// The inscribed radius is set from the robot's half width by the frontier explorer.
  GridPathParams path;
  PathTrackerParams tracker;
  double planner_patience_s = 5.0;        ///< move_base's default [s], (0, 600]
  double controller_patience_s = 15.0;    ///< move_base's default [s], (0, 600]
  bool recovery_behavior_enabled = true;  ///< move_base's default
  bool clearing_rotation_allowed = true;  ///< move_base's default
  RotateParams rotate;                    ///< rotate_recovery's defaults
};

/// Throws std::invalid_argument naming the bad field.
void validate(const MoveBaseParams& params);

enum class MoveBaseState { kIdle, kPlanning, kControlling, kClearing, kSucceeded, kAborted };
const char* to_string(MoveBaseState state);

enum class Recovery { kConservativeReset, kRotate, kAggressiveReset };

class MoveBase {
 public:
  /// Throws std::invalid_argument on a bad configuration.
  MoveBase(const MoveBaseParams& params, const RobotConfig& robot, const ControlConfig& control);

  /// A new goal (the map frame; heading `goal_yaw_rad`): PLANNING, the recoveries start over.
  void send_goal(const Vec2& goal_map, double goal_yaw_rad, double time_s);
  /// explore_lite's stop() / a person takes over: back to idle, no goal.
  void cancel();
  /// A SLAM correction: the plan and the goal follow it.
  void reanchor(const Pose2& correction);

  /// One map update (a planning step): plans while PLANNING, re-plans a blocked plan.
  void update(const ExploredGrid& map, const Pose2& pose_map, double time_s);
  /// One control tick: the command after the safety check (zero unless controlling or rotating).
  WheelCommand control(const Pose2& pose_map, double time_s, double dt_s, FootprintSafety& safety,
                       const ExploredGrid& map);

  MoveBaseState state() const { return state_; }
  /// Goal being pursued (PLANNING, CONTROLLING, CLEARING).
  bool active() const;
  const Vec2& goal_map() const { return goal_map_; }
  const std::vector<Vec2>& plan() const { return tracker_.plan(); }
  /// Recoveries run so far, every goal included; of them, rotations.
  int recoveries_run() const { return recoveries_run_; }
  int rotations_run() const { return rotations_run_; }
  /// The recovery running (CLEARING) or next in the list.
  std::optional<Recovery> current_recovery() const;

 private:
  enum class Trigger { kNone, kPlanning, kControlling };
  bool plan_to_goal(const ExploredGrid& map, const Pose2& pose_map);
  bool goal_impassable(const ExploredGrid& map, const Pose2& pose_map) const;
  bool plan_blocked(const ExploredGrid& map, const Pose2& pose_map) const;
  WheelCommand clearing(const Pose2& pose_map, double time_s, FootprintSafety& safety,
                        const ExploredGrid& map);
  void end_recovery(double time_s);
  void start_goal(const Vec2& goal_map, double goal_yaw_rad, double time_s);

  MoveBaseParams params_;
  RobotConfig robot_;
  PathTracker tracker_;
  std::vector<Recovery> recoveries_;
  MoveBaseState state_ = MoveBaseState::kIdle;
  Vec2 goal_map_ = Vec2::Zero();
  double goal_yaw_rad_ = 0.0;
  double last_valid_plan_s_ = 0.0;
  double last_valid_control_s_ = 0.0;
  Trigger trigger_ = Trigger::kNone;
  std::size_t recovery_index_ = 0;
  RotateInPlace rotate_;
  int recoveries_run_ = 0;
  int rotations_run_ = 0;
  struct PendingGoal {
    Vec2 goal_map;
    double goal_yaw_rad;
    double time_s;
  };
  std::optional<PendingGoal> pending_;
};

}  // namespace rb5::baselines
