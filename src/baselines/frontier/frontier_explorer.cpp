#include "baselines/frontier/frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5::baselines {

namespace {

constexpr double kBlacklistToleranceCells = 5.0;  // explore.cpp's goalOnBlacklist tolerance
constexpr double kSameGoalM = 0.01;               // explore.cpp's Point operator==

FrontierConfig with_robot(FrontierConfig c, const Config& core) {
  GridPathParams& path = c.move_base.path;
  path.inscribed_radius_m = core.robot.half_width_m();
  path.inflation_radius_m = std::max(path.inflation_radius_m, path.inscribed_radius_m);
  return c;
}

// move_base's local costmap (rolling window, track_unknown_space false) treats never-seen cells
// as free: unless told otherwise they do not block the robot's turns here either.
FootprintSafetyParams safety_params(const Config& core, const FrontierConfig& c) {
  FootprintSafetyParams p = footprint_safety_params(core.robot, core.control, core.explorer);
  p.unknown_blocks_sweep = c.unknown_blocks_turns;
  return p;
}

FrontierConfig validated(FrontierConfig c) {
  validate(c);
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
  validate(c.move_base);
}

FrontierExplorer::FrontierExplorer(const Config& core, const FrontierConfig& config)
    : core_(core),
      config_(validated(with_robot(config, core))),
      perception_(core.perception, core.camera, core.robot),
      safety_(safety_params(core, config)),
      move_base_(config_.move_base, core.robot, core.control),
      spin_(config_.move_base.rotate, core.robot.max_turn_rate_radps),
      spin_pending_(config_.spin_at_goal) {}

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

  move_base_.update(grid_, pose_map, time_s);
  goal_done();
  if (!spin_pending_ && (time_s + 1e-9 >= next_plan_s_ || plan_now_)) {
    plan_now_ = false;
    while (next_plan_s_ <= time_s + 1e-9) next_plan_s_ += 1.0 / config_.planner_frequency_hz;
    make_plan(pose_map, time_s);
  }
  sync_state();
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
      move_base_.cancel();
      goal_outstanding_ = false;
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
    ++goals_sent_;
    move_base_.send_goal(target, slam_yaw_rad_, time_s);
    goal_outstanding_ = true;
    return;
  }
}

void FrontierExplorer::goal_done() {
  if (!goal_outstanding_) return;
  const MoveBaseState s = move_base_.state();
  if (s != MoveBaseState::kSucceeded && s != MoveBaseState::kAborted) return;
  goal_outstanding_ = false;
  if (s == MoveBaseState::kAborted) blacklist_.push_back(move_base_.goal_map());
  if (s == MoveBaseState::kSucceeded && config_.spin_at_goal) spin_pending_ = true;
  plan_now_ = true;  // explore_lite: a 0 s timer to makePlan()
}

void FrontierExplorer::sync_state() {
  if (state_ == ExplorerState::kManual || state_ == ExplorerState::kDone) return;
  state_ = move_base_.active() ? ExplorerState::kTravelling : ExplorerState::kExploring;
}

WheelCommand FrontierExplorer::control(const Pose2& pose_map, double time_s) {
  if (!pose_map.is_finite() || !std::isfinite(time_s)) {
    throw std::invalid_argument("FrontierExplorer::control: non-finite pose or time");
  }
  const double dt = have_control_ ? std::clamp(time_s - last_control_s_, 0.0, 0.5) : 0.0;
  if (jump_pending_ && have_control_) {
    // A SLAM correction: the kept points and the plan follow it, the map starts a new epoch.
    const Pose2 correction = pose_map.compose(last_pose_.inverse());
    safety_.reanchor(correction);
    move_base_.reanchor(correction);
    grid_.new_epoch();
  }
  jump_pending_ = false;
  have_control_ = true;
  last_control_s_ = time_s;
  last_pose_ = pose_map;
  if (grid_.empty()) return {};

  if (state_ == ExplorerState::kManual || state_ == ExplorerState::kDone) return {};
  if (spin_pending_ && !move_base_.active()) {
    if (!spin_.running()) {
      spin_.start(pose_map);
      ++spins_;
    }
    WheelCommand cmd;
    if (spin_.step(pose_map, safety_, grid_, cmd) == RotateInPlace::Status::kRunning) return cmd;
    spin_pending_ = false;
    plan_now_ = true;
    return {};
  }
  const WheelCommand cmd = move_base_.control(pose_map, time_s, dt, safety_, grid_);
  goal_done();
  sync_state();
  return cmd;
}

void FrontierExplorer::take_manual() {
  move_base_.cancel();
  goal_outstanding_ = false;
  spin_ = RotateInPlace(config_.move_base.rotate, core_.robot.max_turn_rate_radps);
  state_ = ExplorerState::kManual;
}

void FrontierExplorer::hand_back() {
  state_ = ExplorerState::kExploring;
  plan_now_ = true;
}

}  // namespace rb5::baselines
