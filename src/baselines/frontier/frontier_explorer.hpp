// The `frontier` baseline: explore_lite's exploration loop (hrnr/m-explore explore.cpp) driving
// move_base (move_base.hpp), on a SLAM-like map built from the same camera frames rb5 sees.
//
// Every 1 / planner_frequency s (makePlan): search the frontiers, take the cheapest one whose
// centroid is not within 5 cells of a blacklisted goal (none: exploration stops, Done); a
// different goal, or the same goal with a smaller min_distance, is progress; no progress for
// progress_timeout s blacklists the goal and chooses again; the same goal is not re-sent. A
// goal move_base ABORTS is blacklisted; after any result (SUCCEEDED or ABORTED) explore_lite
// plans again at once. Goals carry the identity orientation: yaw 0 of the SLAM map frame.
// explore_lite never asks for help. The `frontier-spin` variant (spin_at_goal) turns a full
// turn at the start and at each goal reached before it plans.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "baselines/common/exploration_planner.hpp"
#include "baselines/common/frame_input_check.hpp"
#include "baselines/frontier/frontier_config.hpp"
#include "config/config.hpp"
#include "explorer/explored_grid.hpp"
#include "perception/perception.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5::baselines {

class FrontierExplorer final : public ExplorationPlanner {
 public:
  /// Throws std::invalid_argument naming the bad field of either configuration.
  FrontierExplorer(const Config& core, const FrontierConfig& config);

  const char* name() const override { return config_.spin_at_goal ? "frontier-spin" : "frontier"; }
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
  const std::vector<Vec2>& path() const { return move_base_.plan(); }
  /// move_base is pursuing a goal (planning, driving or recovering).
  bool has_goal() const { return move_base_.active(); }
  const Vec2& goal_map() const { return move_base_.goal_map(); }
  int goals_sent() const { return goals_sent_; }
  const MoveBase& move_base() const { return move_base_; }
  /// Full turns of the `frontier-spin` variant started so far.
  int spins() const { return spins_; }

 private:
  void make_plan(const Pose2& pose_map, double time_s);
  bool on_blacklist(const Vec2& goal_map) const;
  /// explore_lite's reachedGoal(): a finished move_base goal.
  void goal_done();
  void sync_state();

  Config core_;
  FrontierConfig config_;
  Perception perception_;
  FootprintSafety safety_;
  MoveBase move_base_;
  RotateInPlace spin_;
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
  bool goal_outstanding_ = false;  // a goal sent whose result explore_lite has not handled
  bool spin_pending_ = false;      // frontier-spin: turn before the next plan
  int spins_ = 0;

  bool have_control_ = false;
  double last_control_s_ = 0.0;
  Pose2 last_pose_;
  bool jump_pending_ = false;
  FrameInputCheck input_check_;
};

}  // namespace rb5::baselines
