#include "baselines/frontier/frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "path/path_factory.hpp"

namespace rb5::baselines {

namespace {

constexpr double kBlacklistToleranceCells = 5.0;  // explore.cpp's goalOnBlacklist tolerance
constexpr double kSameGoalM = 0.01;               // explore.cpp's Point operator==

FrontierConfig with_robot(FrontierConfig c, const Config& core) {
  c.path.inscribed_radius_m = core.robot.half_width_m();
  c.path.inflation_radius_m = std::max(c.path.inflation_radius_m, c.path.inscribed_radius_m);
  return c;
}

}  // namespace

void validate(const FrontierConfig& c) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("frontier planner: " + what);
  };
  if (!(c.search.potential_scale >= 0.0 && c.search.potential_scale < 1e6))
    bad("potential_scale must be in [0, 1e6)");
  if (!(c.search.gain_scale >= 0.0 && c.search.gain_scale < 1e6))
    bad("gain_scale must be in [0, 1e6)");
  if (!(c.search.min_frontier_size_m >= 0.0 && c.search.min_frontier_size_m < 100.0))
    bad("min_frontier_size_m must be in [0, 100) m");
  if (!(c.planner_frequency_hz > 0.0 && c.planner_frequency_hz <= 10.0))
    bad("planner_frequency_hz must be in (0, 10] Hz");
  if (!(c.progress_timeout_s > 0.0 && c.progress_timeout_s < 1e5))
    bad("progress_timeout_s must be in (0, 1e5) s");
  if (!(c.map_resolution_m >= 0.02 && c.map_resolution_m <= 0.2))
    bad("map_resolution_m must be in [0.02, 0.2] m");
  if (!(c.goal_tolerance_m > 0.0 && c.goal_tolerance_m <= 2.0))
    bad("goal_tolerance_m must be in (0, 2] m");
  if (!(c.yaw_goal_tolerance_rad > 0.0 && c.yaw_goal_tolerance_rad <= 3.2))
    bad("yaw_goal_tolerance_rad must be in (0, 3.2] rad");
  if (!(c.waypoint_tolerance_m > 0.0 && c.waypoint_tolerance_m <= 3.0))
    bad("waypoint_tolerance_m must be in (0, 3] m");
  if (!(c.lookahead_m > 0.0 && c.lookahead_m <= 3.0)) bad("lookahead_m must be in (0, 3] m");
  if (!(c.blocked_replan_s > 0.0 && c.blocked_replan_s <= 60.0))
    bad("blocked_replan_s must be in (0, 60] s");
  validate(c.path);
}

FrontierExplorer::FrontierExplorer(const Config& core, const FrontierConfig& config)
    : core_(core),
      config_(with_robot(config, core)),
      perception_(core.perception, core.camera, core.robot),
      safety_(footprint_safety_params(core.robot, core.control, core.explorer)),
      controller_(core.robot, core.control) {
  validate(config_);
}

bool FrontierExplorer::on_blacklist(const Vec2& goal) const {
  const double tol = kBlacklistToleranceCells * grid_.cell_m();
  return std::any_of(blacklist_.begin(), blacklist_.end(), [&](const Vec2& b) {
    return std::abs(goal.x() - b.x()) < tol && std::abs(goal.y() - b.y()) < tol;
  });
}

void FrontierExplorer::update(const DepthImageView& depth, const Pose2& pose_map, double time_s) {
  update(perception_.update(depth), pose_map, time_s);
}

void FrontierExplorer::update(const Scan& scan, const Pose2& pose_map, double time_s) {
  input_check_.check("FrontierExplorer", pose_map, time_s);
  if (grid_.empty()) {
    // The SLAM map starts where the robot does (gmapping's map frame).
    grid_ = ExploredGrid(pose_map.position(), core_.explorer.grid_size_m, config_.map_resolution_m);
    grid_.set_clearing(core_.explorer.clear_from_m, core_.explorer.clear_short_m);
    slam_origin_map_ = pose_map.position();
    slam_yaw_rad_ = pose_map.yaw_rad;
    next_plan_s_ = time_s;
  }
  last_scan_ = scan;
  last_scan_pose_ = pose_map;
  safety_.set_scan(scan, pose_map);
  std::size_t observed = 0;
  for (bool b : scan.free_space.observed) observed += b ? 1 : 0;
  const bool blind =
      scan.free_space.size() == 0 ||
      static_cast<double>(observed) <
          core_.explorer.min_observed_fraction * static_cast<double>(scan.free_space.size());
  if (!blind) grid_.mark_scan(scan, pose_map);
  if (state_ == ExplorerState::kManual || state_ == ExplorerState::kDone) return;

  if (has_goal_ && !replan_) replan_ = path_blocked(pose_map);
  if (time_s + 1e-9 >= next_plan_s_ || plan_now_) {
    plan_now_ = false;
    while (next_plan_s_ <= time_s + 1e-9) next_plan_s_ += 1.0 / config_.planner_frequency_hz;
    make_plan(pose_map, time_s);
  }
  if (has_goal_ && replan_) replan_path(pose_map);
}

void FrontierExplorer::make_plan(const Pose2& pose_map, double time_s) {
  const CostGrid grid = cost_grid_from(grid_, pose_map.position());
  const std::vector<Frontier> frontiers =
      search_frontiers(grid, pose_map.position(), slam_origin_map_, config_.search);
  // explore.cpp's makePlan(), its recursion after a blacklisting as a loop over the same search
  // (the map does not change in between).
  for (;;) {
    const auto f = std::find_if_not(frontiers.begin(), frontiers.end(), [&](const Frontier& x) {
      return on_blacklist(x.centroid_map);
    });
    if (f == frontiers.end()) {
      state_ = ExplorerState::kDone;  // stop(): no frontier, or all blacklisted
      has_goal_ = false;
      path_.clear();
      return;
    }
    const Vec2 target = f->centroid_map;
    const bool same_goal = have_prev_goal_ && (prev_goal_map_ - target).norm() < kSameGoalM;
    have_prev_goal_ = true;
    prev_goal_map_ = target;
    if (!same_goal || prev_distance_ > f->min_distance) {
      last_progress_s_ = time_s;
      prev_distance_ = f->min_distance;
    }
    if (time_s - last_progress_s_ > config_.progress_timeout_s) {
      blacklist_.push_back(target);
      continue;
    }
    if (same_goal) return;
    if (send_goal(grid, target, pose_map)) return;
    blacklist_.push_back(target);  // move_base aborted: reachedGoal() blacklists, plans again
  }
}

bool FrontierExplorer::send_goal(const CostGrid& grid, const Vec2& target_map,
                                 const Pose2& pose_map) {
  ++goals_sent_;
  const GridPath plan =
      plan_grid_path(inflate(grid, config_.path), pose_map.position(), target_map, config_.path);
  has_goal_ = plan.found;
  at_goal_ = false;
  goal_map_ = target_map;
  path_ = plan.waypoints_map;
  waypoint_ = 0;
  replan_ = false;
  blocked_since_s_ = -1.0;
  state_ = plan.found ? ExplorerState::kTravelling : ExplorerState::kExploring;
  return plan.found;
}

bool FrontierExplorer::path_blocked(const Pose2& pose_map) const {
  // A waypoint ahead (beyond the escape radius) now within the inscribed radius of an occupied
  // cell: the costmap has changed under the path.
  const double r_m = config_.path.inscribed_radius_m;
  const int r = static_cast<int>(std::ceil(r_m / grid_.cell_m()));
  for (std::size_t k = waypoint_; k < path_.size(); ++k) {
    if ((path_[k] - pose_map.position()).norm() <= config_.path.escape_radius_m) continue;
    const auto c = grid_.index_of(path_[k]);
    if (!c) continue;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const GridIndex i{c->ix + dx, c->iy + dy};
        if (grid_.cell_m() * std::hypot(dx, dy) > r_m || !grid_.inside_bounds(i)) continue;
        if (grid_.at(i) == CellState::kOccupied) return true;
      }
    }
  }
  return false;
}

void FrontierExplorer::replan_path(const Pose2& pose_map) {
  replan_ = false;
  blocked_since_s_ = -1.0;
  const GridPath plan =
      plan_grid_path(inflate(cost_grid_from(grid_, pose_map.position()), config_.path),
                     pose_map.position(), goal_map_, config_.path);
  if (plan.found) {
    path_ = plan.waypoints_map;
    waypoint_ = 0;
    return;
  }
  at_goal_ = false;
  // move_base gives the goal up: explore_lite blacklists it and plans again at once.
  blacklist_.push_back(goal_map_);
  has_goal_ = false;
  path_.clear();
  state_ = ExplorerState::kExploring;
  plan_now_ = true;
}

WheelCommand FrontierExplorer::control(const Pose2& pose_map, double time_s) {
  if (!pose_map.is_finite() || !std::isfinite(time_s)) {
    throw std::invalid_argument("FrontierExplorer::control: non-finite pose or time");
  }
  const double dt = have_control_ ? std::clamp(time_s - last_control_s_, 0.0, 0.5) : 0.0;
  if (jump_pending_ && have_control_) {
    // A SLAM correction: the kept points and the path follow it, the map starts a new epoch.
    const Pose2 correction = pose_map.compose(last_pose_.inverse());
    safety_.reanchor(correction);
    for (Vec2& p : path_) p = correction.to_parent(p);
    grid_.new_epoch();
  }
  jump_pending_ = false;
  have_control_ = true;
  last_control_s_ = time_s;
  last_pose_ = pose_map;
  if (grid_.empty()) return {};
  const double half_length = 0.5 * core_.robot.length_m, half_width = core_.robot.half_width_m();
  grid_.mark_footprint_free(pose_map, half_length - grid_.cell_m(), half_width - grid_.cell_m());
  if (state_ != ExplorerState::kTravelling || !has_goal_) return {};

  const Vec2 p = pose_map.position();
  while (waypoint_ < path_.size() && (path_[waypoint_] - p).norm() < config_.waypoint_tolerance_m) {
    ++waypoint_;
  }
  if ((goal_map_ - p).norm() < config_.goal_tolerance_m || waypoint_ >= path_.size()) {
    at_goal_ = true;
  }
  WheelCommand cmd;
  if (at_goal_) {
    // explore_lite's goal orientation is the identity quaternion: move_base turns to yaw 0 of
    // the SLAM map frame (the start heading) before it reports SUCCEEDED.
    const double error = wrap_angle(slam_yaw_rad_ - pose_map.yaw_rad);
    if (std::abs(error) <= config_.yaw_goal_tolerance_rad) {
      // SUCCEEDED: explore_lite plans again (the same goal is not re-sent).
      has_goal_ = false;
      at_goal_ = false;
      path_.clear();
      state_ = ExplorerState::kExploring;
      plan_now_ = true;
      return {};
    }
    cmd = {0.0, std::copysign(core_.explorer.recovery_turn_rate_radps, error)};
  } else {
    std::size_t aim = waypoint_;
    while (aim + 1 < path_.size() && (path_[aim + 1] - p).norm() <= config_.lookahead_m) ++aim;
    controller_.set_path(make_line(p, path_[aim]), 1.0, core_.control.k_e_sharp);
    cmd = controller_.update({pose_map, dt, std::numeric_limits<double>::infinity()}).command;
  }
  cmd = saturate_skid_steer(cmd, core_.robot, core_.control.track_width_m);
  safety_.gather(pose_map, grid_);
  const SafetyVerdict safe = safety_.filter(cmd, pose_map, true);
  const bool held =
      std::abs(safe.command.linear_mps) < 1e-3 && std::abs(safe.command.angular_radps) < 0.05;
  if (!held) {
    blocked_since_s_ = -1.0;
  } else if (blocked_since_s_ < 0.0) {
    blocked_since_s_ = time_s;
  } else if (time_s - blocked_since_s_ > config_.blocked_replan_s) {
    if (at_goal_) {
      // Cannot turn to the goal heading here: move_base gives up (ABORTED), explore_lite
      // blacklists the goal and plans again.
      blacklist_.push_back(goal_map_);
      has_goal_ = false;
      at_goal_ = false;
      path_.clear();
      state_ = ExplorerState::kExploring;
      plan_now_ = true;
      return {};
    }
    replan_ = true;  // re-planned at the next frame
  }
  return safe.command;
}

void FrontierExplorer::take_manual() {
  state_ = ExplorerState::kManual;
}

void FrontierExplorer::hand_back() {
  state_ = ExplorerState::kExploring;
  has_goal_ = false;
  at_goal_ = false;
  path_.clear();
  plan_now_ = true;
}

}  // namespace rb5::baselines
