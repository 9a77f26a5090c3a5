// One simulated exploration run: the world, the D435-like camera, the skid-steer body, the pose
// source (perfect or SLAM-like), the compute-time model and the scripted operator around the
// exploration core's Explorer (paper Algorithm 1). Time is simulated: step() advances one control
// tick (default 20 Hz); planning steps happen at the planning rate when the computer is not busy
// and take effect after their latency. The explorer gets the (SLAM) map pose; collisions, the
// coverage truth and the metrics use the true pose.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "baselines/planner_factory.hpp"
#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "perception/scan.hpp"
#include "sim/collision_map.hpp"
#include "sim/compute_model.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/depth_camera.hpp"
#include "sim/pose_source.hpp"
#include "sim/reachable_space.hpp"
#include "sim/scripted_operator.hpp"
#include "sim/skid_steer_robot.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

struct SimulationConfig {
  Config core;                    ///< the exploration core (robot, camera, perception, ...)
  double control_rate_hz = 20.0;  ///< explorer.control() and operator commands [Hz]
  double physics_dt_s = 0.01;     ///< integration step of the body [s]
  ComputeModelConfig compute;     ///< planning rate, latency, busy periods
  DepthNoiseConfig depth;
  SlipConfig slip;
  PoseMode pose_mode = PoseMode::kPerfect;
  SlamDriftConfig slam;
  OperatorConfig human;
  /// The exploration decision (rb5, frontier or gap); everything else is the same for all.
  baselines::PlannerOptions planner;
  double max_time_s = 1200.0;         ///< simulated time limit [s]
  double trajectory_period_s = 0.25;  ///< trajectory sample spacing [s]
  std::uint64_t seed = 1;
  /// Benchmarks: wraps the planner the run drives (to record its calls, rb5_bench_planning),
  /// given the planner as made and the core configuration it was made with. Empty: unwrapped.
  std::function<std::unique_ptr<baselines::ExplorationPlanner>(
      std::unique_ptr<baselines::ExplorationPlanner>, const Config&)>
      wrap_planner;
};

/// One row of trajectory.csv.
struct TrajectorySample {
  double time_s = 0.0;
  Pose2 true_map;
  Pose2 slam_map;
  double coverage = 0.0;
  double distance_m = 0.0;  ///< odometer of the true body so far (coverage over distance)
  ExplorerState state = ExplorerState::kExploring;
  bool manual = false;
};

/// The view at the first detection of a named obstacle (an inset of the picture).
struct ObstacleSnapshot {
  std::string obstacle;
  double time_s = 0.0;
  Pose2 true_map;
  Pose2 scan_pose_map;  ///< the (SLAM) pose the scan is anchored at
  Scan scan;            ///< base_link at scan_pose_map
  bool has_phi = false;
  PathFunction phi;
  double direction_sign = 1.0;
  double k_e = 0.1;
};

struct Intervention {
  double start_s = 0.0;
  double end_s = 0.0;
  Pose2 start_true_map;
  std::string reason;  ///< the explorer's stuck reason
  std::string cause;   ///< why the planner could not go on (rb5: HelpCause; empty otherwise)
  Pose2 start_map;     ///< the explorer's own pose estimate at the request
  double driven_m = 0.0;
  bool gave_up = false;
};

/// A collision of the true footprint (the body stopped).
struct CollisionEvent {
  double time_s = 0.0;
  Pose2 true_map;
  WheelCommand command;  ///< what was commanded
  ExplorerState state = ExplorerState::kExploring;
  bool manual = false;
};

struct RunMetrics {
  std::string world;
  std::string planner;     ///< rb5, frontier or gap
  std::string end_reason;  ///< done, goal_reached, max_time, nothing_left, operator_gave_up
  double coverage = 0.0;
  std::size_t reachable_free_cells = 0;
  double reachable_free_area_m2 = 0.0;
  int collisions = 0;
  int interventions = 0;
  int stuck_events = 0;
  int recoveries = 0;
  int loop_closures = 0;
  double distance_m = 0.0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::optional<double> t90_s;
  std::optional<double> t99_s;
  std::optional<double> distance_to_90_m;  ///< distance driven when coverage first reached 90 %
  double interventions_per_hour = 0.0;     ///< interventions per hour of simulated time
  /// Commanded to stand (|v| and |w| ~ 0) while Exploring, Recovering or Travelling (not
  /// Manual, Stuck or Done): in total, and the longest such stand [s].
  double standing_s = 0.0;
  double standing_max_s = 0.0;
  std::size_t planning_steps = 0;
  long planning_skipped = 0;
  double planning_ms_mean = 0.0;
  double planning_ms_max = 0.0;
  double planning_rate_hz = 0.0;
  bool goal_reached = false;
  double final_pose_error_m = 0.0;
  double max_pose_error_m = 0.0;
};

class Simulation {
 public:
  /// Throws std::invalid_argument on a bad configuration (from the explorer's validation too).
  Simulation(const World& world, const SimulationConfig& config);
  ~Simulation();

  /// One control tick. False once the run has ended.
  bool step();
  /// Runs to the end; `progress` (may be empty) is called about every `progress_every_s` of sim
  /// time.
  void run(const std::function<void(const Simulation&)>& progress = {},
           double progress_every_s = 5.0);

  bool finished() const { return finished_; }
  double time_s() const { return time_s_; }
  double coverage() const { return coverage_.coverage(); }
  const RunMetrics& metrics() const { return metrics_; }
  const std::vector<TrajectorySample>& trajectory() const { return trajectory_; }
  const std::vector<ObstacleSnapshot>& snapshots() const { return snapshots_; }
  const std::vector<Intervention>& interventions() const { return interventions_; }
  const std::vector<CollisionEvent>& collision_log() const { return collision_log_; }
  /// The exploration decision in use.
  const baselines::ExplorationPlanner& planner() const { return *planner_; }
  /// rb5's Explorer; throws std::logic_error when the run uses a baseline planner.
  const Explorer& explorer() const;
  const World& world() const { return world_; }
  const ReachableSpace& reachable() const { return reachable_; }
  const CoverageTracker& coverage_tracker() const { return coverage_; }
  const SkidSteerRobot& robot() const { return robot_; }
  const PoseSource& pose_source() const { return pose_; }
  const ScriptedOperator& human() const { return human_; }
  const RobotConfig& robot_config() const { return config_.core.robot; }
  double explorer_config_clearance() const { return config_.core.robot.clearance_m; }

 private:
  void planning_tick();
  void apply_plan();
  void control_tick();
  void count_standing(const WheelCommand& command);
  void check_state();  ///< stuck -> the operator takes over; done -> the run ends
  void finish(const std::string& reason);
  void record_sample();

  const World& world_;
  SimulationConfig config_;
  CollisionMap collision_;
  ReachableSpace reachable_;
  CoverageTracker coverage_;
  DepthCamera camera_;
  SkidSteerRobot robot_;
  PoseSource pose_;
  ComputeModel compute_;
  ScriptedOperator human_;
  std::unique_ptr<baselines::ExplorationPlanner> planner_;
  Explorer* rb5_ = nullptr;  ///< planner_'s Explorer when it is rb5's

  double time_s_ = 0.0;
  double next_plan_s_ = 0.0;
  double next_sample_s_ = 0.0;
  long tick_ = 0;
  bool finished_ = false;
  bool manual_ = false;
  bool pending_plan_ = false;
  Pose2 pending_pose_map_;
  std::vector<std::size_t> pending_detections_;
  ExplorerState last_state_ = ExplorerState::kExploring;
  double standing_since_s_ = -1.0;  ///< the current stand's start (-1: moving)
  double planning_ms_sum_ = 0.0;
  double wall_start_s_ = 0.0;
  RunMetrics metrics_;
  std::vector<TrajectorySample> trajectory_;
  std::vector<ObstacleSnapshot> snapshots_;
  std::vector<Intervention> interventions_;
  std::vector<CollisionEvent> collision_log_;
};

}  // namespace rb5::sim
