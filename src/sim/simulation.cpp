#include "sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "baselines/rb5_planner.hpp"
#include "sim/sim_setup.hpp"

namespace rb5::sim {

namespace {

double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The core as this simulation runs it: the world's boundary, and the planning period of the
// simulated computer (the explorer's stale-frame limit counts from it).
Config core_for(const Config& core, const World& world, const ComputeModelConfig& compute) {
  Config c = core;
  if (!world.boundary_map.empty()) c.explorer.boundary_map = world.boundary_map;
  c.explorer.planning_period_s = 1.0 / compute.planning_rate_hz;
  return c;
}

std::unique_ptr<baselines::ExplorationPlanner> planner_for(const SimulationConfig& config,
                                                           const World& world) {
  const Config core = core_for(config.core, world, config.compute);
  std::unique_ptr<baselines::ExplorationPlanner> planner =
      baselines::make_planner(config.planner, core);
  if (config.wrap_planner) return config.wrap_planner(std::move(planner), core);
  return planner;
}

}  // namespace

Simulation::Simulation(const World& world, const SimulationConfig& config)
    : world_(world),
      config_(config),
      collision_(world.grid, config.core.robot),
      reachable_(reachable_space_for(world, collision_, config.core)),
      coverage_(coverage_tracker_for(world, reachable_, config.core)),
      camera_(config.core.camera, config.depth, sim_seeds(config.seed).camera),
      robot_(collision_, config.core.robot, config.slip, world.start_map,
             sim_seeds(config.seed).body),
      pose_(config.pose_mode, config.slam, world.start_map, sim_seeds(config.seed).pose),
      compute_(config.compute, sim_seeds(config.seed).compute),
      human_(collision_, reachable_, config.human),
      planner_(planner_for(config, world)) {
  if (auto* rb5 = dynamic_cast<baselines::Rb5Planner*>(planner_.get())) rb5_ = &rb5->explorer();
  if (!(config_.control_rate_hz >= 1.0 && config_.control_rate_hz <= 200.0)) {
    throw std::invalid_argument("control rate must be in [1, 200] Hz");
  }
  if (!(config_.physics_dt_s > 0.0) || config_.physics_dt_s > 1.0 / config_.control_rate_hz) {
    throw std::invalid_argument("physics step must be in (0, control period]");
  }
  if (!(config_.max_time_s > 0.0)) throw std::invalid_argument("max time must be positive");
  camera_.set_blocking_height(config_.core.robot.clearance_m);
  metrics_.world = world.name;
  metrics_.planner = planner_->name();
  metrics_.reachable_free_cells = reachable_.free_cells;
  metrics_.reachable_free_area_m2 = static_cast<double>(reachable_.free_cells) *
                                    world.grid.resolution_m * world.grid.resolution_m;
  metrics_.planning_rate_hz = config_.compute.planning_rate_hz;
  wall_start_s_ = wall_now_s();
  record_sample();
}

Simulation::~Simulation() = default;

const Explorer& Simulation::explorer() const {
  if (rb5_ == nullptr) {
    throw std::logic_error(std::string("Simulation::explorer(): the run uses the '") +
                           planner_->name() + "' planner, not rb5's Explorer");
  }
  return *rb5_;
}

void Simulation::record_sample() {
  TrajectorySample s;
  s.time_s = time_s_;
  s.true_map = robot_.pose_map();
  s.slam_map = pose_.estimate_map();
  s.coverage = coverage_.coverage();
  s.distance_m = metrics_.distance_m;
  s.state = planner_->state();
  s.manual = manual_;
  trajectory_.push_back(s);
}

void Simulation::planning_tick() {
  if (!compute_.start_step(time_s_)) return;
  // The frame and the pose at the frame's time; the result takes effect after the latency.
  camera_.render(world_.grid, robot_.pose_map());
  pending_pose_map_ = pose_.estimate_map();
  pending_plan_ = true;
  const std::vector<std::size_t>& detected = coverage_.observe(camera_);
  pending_detections_.insert(pending_detections_.end(), detected.begin(), detected.end());
  const double c = coverage_.coverage();
  if (!metrics_.t90_s && c >= 0.90) {
    metrics_.t90_s = time_s_;
    metrics_.distance_to_90_m = metrics_.distance_m;
  }
  if (!metrics_.t99_s && c >= 0.99) metrics_.t99_s = time_s_;
}

void Simulation::apply_plan() {
  pending_plan_ = false;
  compute_.finish_step();
  DepthImageView view;
  view.data = camera_.buffer().data();
  view.width_px = config_.core.camera.intrinsics.width_px;
  view.height_px = config_.core.camera.intrinsics.height_px;
  view.row_stride_px = static_cast<std::size_t>(view.width_px);
  view.depth_scale_m = config_.core.camera.depth_scale_m;
  view.intrinsics = config_.core.camera.intrinsics;
  const double w0 = wall_now_s();
  planner_->update(view, pending_pose_map_, time_s_);
  const double ms = (wall_now_s() - w0) * 1000.0;
  planning_ms_sum_ += ms;
  metrics_.planning_ms_max = std::max(metrics_.planning_ms_max, ms);
  ++metrics_.planning_steps;

  for (std::size_t id : pending_detections_) {
    ObstacleSnapshot snap;
    snap.obstacle = world_.obstacles[id].name;
    snap.time_s = time_s_;
    snap.true_map = robot_.pose_map();
    snap.scan_pose_map = planner_->last_scan_pose();
    snap.scan = planner_->last_scan();
    if (rb5_ != nullptr) {  // the baselines have no phi to draw
      const ExplorerOutput& out = rb5_->output();
      snap.has_phi = out.state != ExplorerState::kStuck && out.state != ExplorerState::kManual;
      snap.phi = out.phi;
      snap.direction_sign = out.direction_sign;
      snap.k_e = out.k_e;
    }
    snapshots_.push_back(std::move(snap));
  }
  pending_detections_.clear();

  check_state();
}

void Simulation::check_state() {
  const ExplorerState state = planner_->state();
  if (state == ExplorerState::kRecovering && last_state_ != ExplorerState::kRecovering) {
    ++metrics_.recoveries;
  }
  if (state == ExplorerState::kStuck && last_state_ != ExplorerState::kStuck && !manual_) {
    ++metrics_.stuck_events;
    // The person at the base station takes over.
    if (human_.begin(robot_.pose_map(), coverage_.seen(), time_s_)) {
      Intervention iv;
      iv.start_s = time_s_;
      iv.start_true_map = robot_.pose_map();
      iv.reason = planner_->stuck_reason();
      if (rb5_ != nullptr) iv.cause = to_string(rb5_->output().help_cause);
      iv.start_map = pose_.estimate_map();
      interventions_.push_back(iv);
      planner_->take_manual();
      manual_ = true;
      ++metrics_.interventions;
    } else {
      finish("nothing_left");
    }
  }
  last_state_ = planner_->state();
  if (last_state_ == ExplorerState::kDone) finish("done");
}

void Simulation::control_tick() {
  WheelCommand command;
  if (manual_) {
    command = to_wheel_command(human_.step(robot_.pose_map(), time_s_), config_.core.robot);
    if (human_.done()) {
      manual_ = false;
      Intervention& iv = interventions_.back();
      iv.end_s = time_s_;
      iv.driven_m = human_.driven_m();
      iv.gave_up = human_.gave_up();
      planner_->hand_back();
      last_state_ = planner_->state();
      command = {};
    }
  } else {
    command = planner_->control(pose_.estimate_map(), time_s_);
    check_state();
    if (manual_ || finished_) command = {};
  }
  count_standing(command);
  const double dt_control = 1.0 / config_.control_rate_hz;
  const int substeps =
      std::max(1, static_cast<int>(std::lround(dt_control / config_.physics_dt_s)));
  const double dt = dt_control / substeps;
  for (int k = 0; k < substeps; ++k) {
    const SkidSteerRobot::StepResult r = robot_.step(command, dt);
    metrics_.distance_m += r.distance_m;
    if (r.new_collision) {
      collision_log_.push_back({time_s_, robot_.pose_map(), command, planner_->state(), manual_});
    }
    pose_.update(robot_.pose_map());
    if (pose_.jumped() && !manual_) planner_->notify_pose_jump();
  }
  metrics_.max_pose_error_m = std::max(metrics_.max_pose_error_m, pose_.position_error_m());
}

// Standing where the explorer drives itself: the time the robot could have been moving.
void Simulation::count_standing(const WheelCommand& command) {
  const ExplorerState state = planner_->state();
  const bool driving_itself =
      !manual_ && !finished_ &&
      (state == ExplorerState::kExploring || state == ExplorerState::kRecovering ||
       state == ExplorerState::kTravelling);
  constexpr double kStillMps = 1e-3, kStillRadps = 1e-3;
  const bool still =
      std::abs(command.linear_mps) < kStillMps && std::abs(command.angular_radps) < kStillRadps;
  if (!driving_itself || !still) {
    standing_since_s_ = -1.0;
    return;
  }
  const double dt = 1.0 / config_.control_rate_hz;
  if (standing_since_s_ < 0.0) standing_since_s_ = time_s_;
  metrics_.standing_s += dt;
  metrics_.standing_max_s = std::max(metrics_.standing_max_s, time_s_ + dt - standing_since_s_);
}

bool Simulation::step() {
  if (finished_) return false;
  const double dt_control = 1.0 / config_.control_rate_hz;
  // Planning: a finished step's result takes effect (after its latency); then, at the rate,
  // a new step starts when the computer is free.
  if (pending_plan_ && time_s_ + 1e-9 >= compute_.ready_at_s()) apply_plan();
  if (finished_) return false;
  if (time_s_ + 1e-9 >= next_plan_s_) {
    planning_tick();
    next_plan_s_ += compute_.period_s();
    if (pending_plan_ && time_s_ + 1e-9 >= compute_.ready_at_s()) apply_plan();  // no latency
    if (finished_) return false;
  }
  control_tick();
  ++tick_;
  time_s_ = static_cast<double>(tick_) * dt_control;
  if (time_s_ + 1e-9 >= next_sample_s_) {
    record_sample();
    next_sample_s_ += config_.trajectory_period_s;
  }
  if (world_.goal &&
      (robot_.pose_map().position() - world_.goal->centre_map).norm() <= world_.goal->radius_m) {
    metrics_.goal_reached = true;
    finish("goal_reached");
  } else if (time_s_ >= config_.max_time_s) {
    finish("max_time");
  }
  return !finished_;
}

void Simulation::finish(const std::string& reason) {
  if (finished_) return;
  finished_ = true;
  if (manual_ && !interventions_.empty()) interventions_.back().end_s = time_s_;
  record_sample();
  metrics_.end_reason = reason;
  metrics_.coverage = coverage_.coverage();
  metrics_.collisions = robot_.collisions();
  metrics_.loop_closures = pose_.loop_closures();
  metrics_.sim_time_s = time_s_;
  metrics_.wall_time_s = wall_now_s() - wall_start_s_;
  metrics_.interventions_per_hour =
      time_s_ > 0.0 ? static_cast<double>(metrics_.interventions) * 3600.0 / time_s_ : 0.0;
  metrics_.planning_skipped = compute_.skipped_steps();
  metrics_.planning_ms_mean = metrics_.planning_steps > 0
                                  ? planning_ms_sum_ / static_cast<double>(metrics_.planning_steps)
                                  : 0.0;
  metrics_.final_pose_error_m = pose_.position_error_m();
}

void Simulation::run(const std::function<void(const Simulation&)>& progress,
                     double progress_every_s) {
  double next_progress = 0.0;
  while (step()) {
    if (progress && time_s_ >= next_progress) {
      progress(*this);
      next_progress = time_s_ + progress_every_s;
    }
  }
  if (progress) progress(*this);
}

}  // namespace rb5::sim
