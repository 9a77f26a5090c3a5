// The `frontier` baseline: explore_lite's exploration loop (hrnr/m-explore explore.cpp) driving
// a move_base-like goal follower, on a SLAM-like map built from the same camera frames rb5 sees.
//
// Every 1 / planner_frequency s (makePlan): search the frontiers, take the cheapest one whose
// centroid is not within 5 cells of a blacklisted goal (none: exploration stops, Done); a
// different goal, or the same goal with a smaller min_distance, is progress; no progress for
// progress_timeout s blacklists the goal and chooses again; the same goal is not re-sent.
// A new goal is planned on the inflated grid (grid_path_planner.hpp); no plan = move_base
// aborts: the goal is blacklisted and a new one chosen at once. Reaching the goal (within the
// goal tolerance, then turned to the goal's heading: yaw 0 of the SLAM map) asks for a new plan
// at the next frame. The path is tracked by rb5's path
// controller aiming ahead on it, through rb5's safety check; it is re-planned when a new
// obstacle lies on it or the safety check holds the robot. explore_lite never asks for help.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "baselines/common/exploration_planner.hpp"
#include "baselines/common/frame_input_check.hpp"
#include "baselines/frontier/frontier_config.hpp"
#include "config/config.hpp"
#include "control/path_controller.hpp"
#include "explorer/explored_grid.hpp"
#include "perception/perception.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5::baselines {

class FrontierExplorer final : public ExplorationPlanner {
 public:
  /// Throws std::invalid_argument naming the bad field of either configuration.
  FrontierExplorer(const Config& core, const FrontierConfig& config);

  const char* name() const override { return "frontier"; }
  void update(const DepthImageView& depth, const Pose2& pose_map, double time_s) override;
  /// The same step from a scan already in base_link at `pose_map` (tests).
  void update(const Scan& scan, const Pose2& pose_map, double time_s);
  WheelCommand control(const Pose2& pose_map, double time_s) override;
  ExplorerState state() const override { return state_; }
  std::string stuck_reason() const override { return {}; }
  void take_manual() override;
  void hand_back() override;
  void notify_pose_jump() override { jump_pending_ = true; }
  const Scan& last_scan() const override { return last_scan_; }
  const Pose2& last_scan_pose() const override { return last_scan_pose_; }

  const ExploredGrid& map() const { return grid_; }
  const std::vector<Vec2>& blacklist() const { return blacklist_; }
  const std::vector<Vec2>& path() const { return path_; }
  bool has_goal() const { return has_goal_; }
  const Vec2& goal_map() const { return goal_map_; }
  int goals_sent() const { return goals_sent_; }

 private:
  void make_plan(const Pose2& pose_map, double time_s);
  bool send_goal(const CostGrid& grid, const Vec2& target_map, const Pose2& pose_map);
  bool on_blacklist(const Vec2& goal_map) const;
  void replan_path(const Pose2& pose_map);
  bool path_blocked(const Pose2& pose_map) const;

  Config core_;
  FrontierConfig config_;
  Perception perception_;
  FootprintSafety safety_;
  PathController controller_;
  ExploredGrid grid_;
  Scan last_scan_;
  Pose2 last_scan_pose_;
  ExplorerState state_ = ExplorerState::kExploring;

  Vec2 slam_origin_map_ = Vec2::Zero();
  double slam_yaw_rad_ = 0.0;  // the SLAM map frame's x axis (the start heading)
  double next_plan_s_ = 0.0;
  bool plan_now_ = true;
  bool have_prev_goal_ = false;
  Vec2 prev_goal_map_ = Vec2::Zero();
  double prev_distance_ = 0.0;
  double last_progress_s_ = 0.0;
  std::vector<Vec2> blacklist_;
  int goals_sent_ = 0;

  bool has_goal_ = false;
  Vec2 goal_map_ = Vec2::Zero();
  std::vector<Vec2> path_;
  std::size_t waypoint_ = 0;
  bool at_goal_ = false;  // at the goal position, turning to the goal heading
  bool replan_ = false;
  double blocked_since_s_ = -1.0;

  bool have_control_ = false;
  double last_control_s_ = 0.0;
  Pose2 last_pose_;
  bool jump_pending_ = false;
  FrameInputCheck input_check_;
};

}  // namespace rb5::baselines
