// rb5's own Explorer behind the ExplorationPlanner interface (the `rb5` planner).
#pragma once

#include "baselines/common/exploration_planner.hpp"
#include "config/config.hpp"
#include "explorer/explorer.hpp"

namespace rb5::baselines {

class Rb5Planner final : public ExplorationPlanner {
 public:
  explicit Rb5Planner(const Config& config) : explorer_(config) {}

  const char* name() const override { return "rb5"; }
  void update(const DepthImageView& depth, const Pose2& pose_map, double time_s) override {
    explorer_.update(depth, pose_map, time_s);
  }
  WheelCommand control(const Pose2& pose_map, double time_s) override {
    return explorer_.control(pose_map, time_s);
  }
  ExplorerState state() const override { return explorer_.state(); }
  std::string stuck_reason() const override { return to_string(explorer_.stuck_reason()); }
  void take_manual() override { explorer_.take_manual(); }
  void hand_back() override { explorer_.hand_back(); }
  void notify_pose_jump() override { explorer_.notify_pose_jump(); }
  const Scan& last_scan() const override { return explorer_.last_scan(); }
  const Pose2& last_scan_pose() const override { return explorer_.last_scan_pose(); }

  Explorer& explorer() { return explorer_; }
  const Explorer& explorer() const { return explorer_; }

 private:
  Explorer explorer_;
};

}  // namespace rb5::baselines
