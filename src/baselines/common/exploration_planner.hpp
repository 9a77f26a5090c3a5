// The exploration decision as the simulator sees it: one camera frame per planning step in, one
// wheel command per control tick out. rb5's Explorer and the baselines (explore_lite's frontier
// explorer, the authors' gap follower) sit behind it, so that a run differs only in this
// decision: the camera, body, SLAM drift, compute model and scripted person stay the same.
#pragma once

#include <string>

#include "common/geometry.hpp"
#include "common/wheel_command.hpp"
#include "explorer/explorer.hpp"
#include "perception/scan.hpp"
#include "perception/sensor_frame.hpp"

namespace rb5::baselines {

class ExplorationPlanner {
 public:
  virtual ~ExplorationPlanner() = default;
  /// "rb5", "frontier" or "gap" (the `--planner` value and metrics.json's `planner`).
  virtual const char* name() const = 0;
  /// One planning step: a depth frame and the (SLAM) map pose at its time; time must not
  /// decrease.
  virtual void update(const DepthImageView& depth, const Pose2& pose_map, double time_s) = 0;
  /// One control tick: the wheel command for now.
  virtual WheelCommand control(const Pose2& pose_map, double time_s) = 0;
  /// Exploring / Travelling while it drives, Stuck when it asks for help, Manual while a person
  /// drives, Done when it has stopped for good.
  virtual ExplorerState state() const = 0;
  /// Why it asks for help (empty when it does not).
  virtual std::string stuck_reason() const = 0;
  virtual void take_manual() = 0;
  virtual void hand_back() = 0;
  /// SLAM corrected the pose (loop closure).
  virtual void notify_pose_jump() = 0;
  /// The last frame's scan (base_link at last_scan_pose()), for the pictures.
  virtual const Scan& last_scan() const = 0;
  virtual const Pose2& last_scan_pose() const = 0;
};

}  // namespace rb5::baselines
