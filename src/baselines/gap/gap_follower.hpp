// The `gap` baseline: the authors' reactive gap follower. Each frame: the largest gap in the
// sorted points (gap_finder.hpp), the line from the robot to the gap's middle (map frame, kept
// until the next frame); each control tick: the heading error to Eq. 4's field on that line
// (k_e 0.2) as bang-bang joystick commands, through rb5's safety check (with the occupied and
// never-seen cells it remembers, as for every planner). No memory of where it has been, no
// termination, no recovery: when the safety check has held it for blocked_to_stuck_s (no
// passable gap) it is stuck and a person drives.
#pragma once

#include <string>

#include "baselines/common/exploration_planner.hpp"
#include "baselines/common/frame_input_check.hpp"
#include "baselines/gap/gap_config.hpp"
#include "baselines/gap/gap_finder.hpp"
#include "config/config.hpp"
#include "explorer/explored_grid.hpp"
#include "path/path_function.hpp"
#include "perception/perception.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5::baselines {

class GapFollower final : public ExplorationPlanner {
 public:
  /// Throws std::invalid_argument naming the bad field.
  GapFollower(const Config& core, const GapConfig& config);

  const char* name() const override { return "gap"; }
  void update(const DepthImageView& depth, const Pose2& pose_map, double time_s) override;
  /// The same step from a scan already in base_link at `pose_map` (tests).
  void update(const Scan& scan, const Pose2& pose_map, double time_s);
  WheelCommand control(const Pose2& pose_map, double time_s) override;
  ExplorerState state() const override { return state_; }
  std::string stuck_reason() const override;
  void take_manual() override;
  void hand_back() override;
  void notify_pose_jump() override { jump_pending_ = true; }
  const Scan& last_scan() const override { return last_scan_; }
  const Pose2& last_scan_pose() const override { return last_scan_pose_; }

  const Gap& last_gap() const { return gap_; }
  const Vec2& target_map() const { return target_map_; }
  int warnings() const { return warnings_; }
  /// The last bang-bang command, before the safety check.
  const JoystickPercent& last_joystick() const { return joystick_; }

 private:
  Config core_;
  GapConfig config_;
  Perception perception_;
  FootprintSafety safety_;
  ExploredGrid grid_;  // only for the safety check's memory
  Scan last_scan_;
  Pose2 last_scan_pose_;
  ExplorerState state_ = ExplorerState::kExploring;
  bool has_line_ = false;
  LinePath line_;
  Vec2 target_map_ = Vec2::Zero();
  Gap gap_;
  int warnings_ = 0;
  JoystickPercent joystick_;
  double blocked_since_s_ = -1.0;
  bool have_control_ = false;
  Pose2 last_pose_;
  bool jump_pending_ = false;
  FrameInputCheck input_check_;
};

}  // namespace rb5::baselines
