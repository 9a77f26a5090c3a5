#include "baselines/frontier/move_base.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5::baselines {

namespace {

// A command the safety check cut to (about) standing still: no valid control.
bool held(const SafetyVerdict& r) {
  return r.stopped && std::abs(r.command.linear_mps) < 1e-3 &&
         std::abs(r.command.angular_radps) < 0.05;
}

}  // namespace

void validate(const MoveBaseParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("frontier planner: " + what);
  };
  if (!(p.planner_patience_s > 0.0 && p.planner_patience_s <= 600.0))
    bad("planner_patience_s must be in (0, 600] s");
  if (!(p.controller_patience_s > 0.0 && p.controller_patience_s <= 600.0))
    bad("controller_patience_s must be in (0, 600] s");
  validate(p.path);
  validate(p.tracker);
  validate(p.rotate);
}

const char* to_string(MoveBaseState state) {
  switch (state) {
    case MoveBaseState::kIdle:
      return "idle";
    case MoveBaseState::kPlanning:
      return "planning";
    case MoveBaseState::kControlling:
      return "controlling";
    case MoveBaseState::kClearing:
      return "clearing";
    case MoveBaseState::kSucceeded:
      return "succeeded";
    case MoveBaseState::kAborted:
      return "aborted";
  }
  return "?";
}

MoveBase::MoveBase(const MoveBaseParams& params, const RobotConfig& robot,
                   const ControlConfig& control)
    : params_(params),
      robot_(robot),
      tracker_(params.tracker, robot, control),
      rotate_(params.rotate, robot.max_turn_rate_radps) {
  validate(params_);
  // move_base's loadDefaultRecoveryBehaviors().
  recoveries_.push_back(Recovery::kConservativeReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(Recovery::kRotate);
  recoveries_.push_back(Recovery::kAggressiveReset);
  if (params_.clearing_rotation_allowed) recoveries_.push_back(Recovery::kRotate);
}

bool MoveBase::active() const {
  return state_ == MoveBaseState::kPlanning || state_ == MoveBaseState::kControlling ||
         state_ == MoveBaseState::kClearing;
}

std::optional<Recovery> MoveBase::current_recovery() const {
  if (recovery_index_ >= recoveries_.size()) return std::nullopt;
  return recoveries_[recovery_index_];
}

void MoveBase::send_goal(const Vec2& goal_map, double goal_yaw_rad, double time_s) {
  if (rotate_.running()) {
    pending_ = PendingGoal{goal_map, goal_yaw_rad, time_s};
    return;
  }
  start_goal(goal_map, goal_yaw_rad, time_s);
}

void MoveBase::start_goal(const Vec2& goal_map, double goal_yaw_rad, double time_s) {
  goal_map_ = goal_map;
  goal_yaw_rad_ = goal_yaw_rad;
  state_ = MoveBaseState::kPlanning;
  last_valid_plan_s_ = time_s;
  last_valid_control_s_ = time_s;
  trigger_ = Trigger::kNone;
  recovery_index_ = 0;
  tracker_.set_plan({}, goal_map_, goal_yaw_rad_);
  pending_.reset();
}

void MoveBase::cancel() {
  state_ = MoveBaseState::kIdle;
  rotate_ = RotateInPlace(params_.rotate, robot_.max_turn_rate_radps);
  pending_.reset();
}

void MoveBase::reanchor(const Pose2& correction) {
  tracker_.reanchor(correction);
  goal_map_ = correction.to_parent(goal_map_);
  goal_yaw_rad_ = wrap_angle(goal_yaw_rad_ + correction.yaw_rad);
  if (pending_) {
    pending_->goal_map = correction.to_parent(pending_->goal_map);
    pending_->goal_yaw_rad = wrap_angle(pending_->goal_yaw_rad + correction.yaw_rad);
  }
}

bool MoveBase::goal_impassable(const ExploredGrid& map, const Pose2& pose_map) const {
  // navfn has no plan to a goal in an occupied cell or within the inscribed radius of one (as
  // inflate() + plan_grid_path() would find, without inflating the whole map first).
  const auto g = map.index_of(goal_map_);
  if (!g) return false;  // off the map: left to the planner
  const double r_m = params_.path.inscribed_radius_m;
  const bool escape =
      (map.centre_of(*g) - pose_map.position()).norm() <= params_.path.escape_radius_m;
  const int r = static_cast<int>(std::ceil(r_m / map.cell_m()));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const GridIndex i{g->ix + dx, g->iy + dy};
      if (!map.inside_bounds(i) || map.at(i) != CellState::kOccupied) continue;
      if (dx == 0 && dy == 0) return true;
      if (!escape && map.cell_m() * std::hypot(dx, dy) <= r_m) return true;
    }
  }
  return false;
}

bool MoveBase::plan_to_goal(const ExploredGrid& map, const Pose2& pose_map) {
  if (goal_impassable(map, pose_map)) return false;
  const GridPath plan =
      plan_grid_path(inflate(cost_grid_from(map, pose_map.position()), params_.path),
                     pose_map.position(), goal_map_, params_.path);
  if (plan.found) tracker_.set_plan(plan.waypoints_map, goal_map_, goal_yaw_rad_);
  return plan.found;
}

bool MoveBase::plan_blocked(const ExploredGrid& map, const Pose2& pose_map) const {
  // A waypoint ahead (beyond the escape radius) now within the inscribed radius of an occupied
  // cell: the costmap has changed under the plan.
  const double r_m = params_.path.inscribed_radius_m;
  const int r = static_cast<int>(std::ceil(r_m / map.cell_m()));
  const std::vector<Vec2>& path = tracker_.plan();
  for (std::size_t k = tracker_.next_waypoint(); k < path.size(); ++k) {
    if ((path[k] - pose_map.position()).norm() <= params_.path.escape_radius_m) continue;
    const auto c = map.index_of(path[k]);
    if (!c) continue;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const GridIndex i{c->ix + dx, c->iy + dy};
        if (map.cell_m() * std::hypot(dx, dy) > r_m || !map.inside_bounds(i)) continue;
        if (map.at(i) == CellState::kOccupied) return true;
      }
    }
  }
  return false;
}

void MoveBase::update(const ExploredGrid& map, const Pose2& pose_map, double time_s) {
  if (map.empty()) return;
  if (state_ == MoveBaseState::kControlling && plan_blocked(map, pose_map)) {
    // The local planner finds no trajectory along the plan: plan again.
    state_ = MoveBaseState::kPlanning;
    last_valid_plan_s_ = time_s;
  }
  if (state_ != MoveBaseState::kPlanning) return;
  if (plan_to_goal(map, pose_map)) {
    state_ = MoveBaseState::kControlling;
    last_valid_plan_s_ = time_s;
    if (trigger_ == Trigger::kPlanning) recovery_index_ = 0;
  } else if (time_s > last_valid_plan_s_ + params_.planner_patience_s) {
    state_ = MoveBaseState::kClearing;
    trigger_ = Trigger::kPlanning;
  }
}

void MoveBase::end_recovery(double time_s) {
  ++recovery_index_;
  state_ = MoveBaseState::kPlanning;
  last_valid_plan_s_ = time_s;
  if (pending_) start_goal(pending_->goal_map, pending_->goal_yaw_rad, time_s);
}

WheelCommand MoveBase::clearing(const Pose2& pose_map, double time_s, FootprintSafety& safety,
                                const ExploredGrid& map) {
  if (!params_.recovery_behavior_enabled || recovery_index_ >= recoveries_.size()) {
    state_ = MoveBaseState::kAborted;  // every recovery has failed
    return {};
  }
  if (recoveries_[recovery_index_] != Recovery::kRotate) {
    // Clearing the obstacle layer: our global costmap is the SLAM map, nothing to clear.
    ++recoveries_run_;
    end_recovery(time_s);
    return {};
  }
  if (!rotate_.running()) {
    rotate_.start(pose_map);
    ++recoveries_run_;
    ++rotations_run_;
  }
  WheelCommand cmd;
  if (rotate_.step(pose_map, safety, map, cmd) == RotateInPlace::Status::kRunning) return cmd;
  end_recovery(time_s);
  return {};
}

WheelCommand MoveBase::control(const Pose2& pose_map, double time_s, double dt_s,
                               FootprintSafety& safety, const ExploredGrid& map) {
  if (state_ == MoveBaseState::kClearing) return clearing(pose_map, time_s, safety, map);
  if (state_ != MoveBaseState::kControlling) return {};
  const TrackerStep step = tracker_.step(pose_map, dt_s);
  if (step.reached) {
    state_ = MoveBaseState::kSucceeded;
    return {};
  }
  safety.gather(pose_map, map);
  const SafetyVerdict safe = safety.filter(step.command, pose_map, true);
  if (!held(safe)) {
    last_valid_control_s_ = time_s;
    if (trigger_ == Trigger::kControlling) recovery_index_ = 0;
    return safe.command;
  }
  if (time_s > last_valid_control_s_ + params_.controller_patience_s) {
    state_ = MoveBaseState::kClearing;
    trigger_ = Trigger::kControlling;
  } else {
    // No valid control: move_base plans again (at the next map update here).
    state_ = MoveBaseState::kPlanning;
    last_valid_plan_s_ = time_s;
  }
  return {};
}

}  // namespace rb5::baselines
