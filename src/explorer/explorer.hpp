// The explorer: paper Algorithm 1 as one object, plus what a real robot needs beyond the paper.
//
// Two calls drive it:
//  - `update()` once per planning step (1-10 Hz, often irregular): a camera frame (depth image or
//    point cloud, run through the owned Perception) or an already computed Scan, the robot's map
//    pose at the frame's time and the time. It marks the seen free space in the explored region P
//    (Line 10), plans (Lines 5-8: candidates, Eq. 10 cost), pushes <phi_t, t> on the coverage
//    stack (Line 9), and runs the termination test (Line 2).
//  - `control()` once per control tick (e.g. 20 Hz): the latest map pose and time -> a wheel
//    command tracking the latest phi with the guiding vector field of Eq. 4 (Line 14), so the robot
//    keeps moving between sparse planning steps. Every tick checks the footprint, predicted under
//    the command, against the last scan's obstacle points kept in the map frame (and the occupied
//    cells of P nearby): it never drives into an obstacle it has seen.
//
// States (ExplorerState):
//  - Exploring: tracking the phi of the local planner.
//  - Recovering: no feasible candidate: turn in place to look around, then back off, then head for
//    the nearest remembered frontier.
//  - Travelling: the local view is exhausted (no new area for a while, e.g. at a dead end or a
//    loop already closed): following a grid path to the nearest reachable remembered frontier.
//  - Stuck: recovery failed (or the camera is blind): the robot stands still and asks for help
//    (Line 6; the radio/base station reads `state()` and `stuck_reason()`).
//  - Manual: a person drives (after `take_manual()`); control() returns zero, update() still marks
//    what the camera sees. `hand_back()` resumes exploring from the new pose.
//  - Done: the bounded space Q (polygon V) is covered, or no frontier is left that the robot's
//    body can reach over seen free cells (Line 2; frontiers behind walls or in gaps narrower than
//    the robot do not count).
//
// SLAM loop closures: a pose change between consecutive calls larger than the robot can drive
// (ExplorerConfig::pose_jump_*) — or `notify_pose_jump()` — re-anchors the kept obstacle points,
// stops, and re-plans at the next update instead of tracking a phi anchored to the stale pose.
// A blind frame (too few observed bins) is never free space: the robot stops and waits.
//
// Units SI, angles in radians, poses are base_link in map (REP-105). Not thread-safe: call
// update() and control() from one thread (or guard them). Errors (update() with a non-finite
// pose or time, time going backwards, bad configuration) throw std::invalid_argument with a
// message naming the quantity; control() answers a non-finite pose or time with a zero command.
//
// Stale information: control() scales its command down to zero as the last frame (update())
// ages past ExplorerConfig::planning_period_s towards planning_period_s + frame_age_margin_s,
// and as the pose ages towards max_pose_age_s; fresh information resumes it.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "explorer/explored_grid.hpp"
#include "explorer/explorer_config.hpp"
#include "path/path_function.hpp"
#include "perception/scan.hpp"
#include "perception/sensor_frame.hpp"
#include "planning/plan_result.hpp"

namespace rb5 {

struct Config;
class Perception;
class CandidatePlanner;
class PathController;
class GlobalLayer;

enum class ExplorerState { kExploring, kRecovering, kTravelling, kStuck, kManual, kDone };
const char* to_string(ExplorerState state);

enum class StuckReason { kNone, kNoFeasiblePath, kBlind, kNoReachableFrontier };
const char* to_string(StuckReason reason);

/// Why the planner could not go on when it asked for help (the log's detail of a StuckReason).
enum class HelpCause {
  kNone,
  kHeldInPlace,  ///< watchdog: no new area and the robot did not move (every command refused)
  kNoProgress,   ///< watchdog: no new area for help_after_s although the robot moved
  kUnseenFromApproach,  ///< at the cell nearest an unreachable frontier, it is still unseen
  kNoApproach,          ///< a frontier is left but no cell to look at it from is reachable
  kNoWayOn,             ///< after a recovery the global layer found no target, only help
  kBlind,               ///< the camera sees too little
};
const char* to_string(HelpCause cause);

/// One entry of the coverage stack <phi, t> (paper Definition 2).
struct CoverageEntry {
  double time_s = 0.0;
  PathFunction phi;  ///< map frame
  Pose2 pose_map;    ///< where the robot was when phi was chosen
};

/// What one planning step produced.
struct ExplorerOutput {
  ExplorerState state = ExplorerState::kExploring;
  StuckReason stuck_reason = StuckReason::kNone;
  HelpCause help_cause = HelpCause::kNone;  ///< Stuck: why (kept until the next request)
  bool new_phi = false;         ///< a phi was chosen at this step (pushed on the coverage stack)
  bool blind = false;           ///< this frame had too little valid depth to plan on
  PathFunction phi;             ///< the phi control() tracks now (map frame)
  double direction_sign = 1.0;  ///< s of Eq. 4 for phi
  double k_e = 0.1;             ///< k_e of Eq. 4 for phi
  double new_area_m2 = 0.0;     ///< free area first seen in this frame
  double explored_area_m2 = 0.0;
  double coverage = 0.0;           ///< of the boundary V when given, NaN otherwise
  std::size_t frontier_cells = 0;  ///< frontier cells of P (the global layer's frontier map)
  Vec2 target_map = Vec2::Zero();  ///< Travelling: the frontier headed for
};

/// What one control tick produced (besides the command).
struct ControlOutput {
  WheelCommand command;
  double obstacle_ahead_m = 0.0;  ///< free distance ahead of the front (last scan + P) [m]
  bool safety_stop = false;       ///< the safety check cut the tracking command
  /// The safety check found no safe motion at all: the robot stands (a substitute, e.g. making
  /// room for a turn, is not held).
  bool safety_held = false;
  bool pose_jump = false;  ///< a SLAM jump was detected at this tick
  /// Stale information (ExplorerConfig::planning_period_s etc.): the age of the last update()'s
  /// frame and of the pose at this tick [s] (frame age 0 before the first update), and the
  /// factor the command's speeds were scaled by (1 fresh, 0 too old).
  double frame_age_s = 0.0;
  double pose_age_s = 0.0;
  double freshness = 1.0;
  /// The pose or a time was not finite: the command is zero and nothing else was updated.
  bool invalid_input = false;
};

class Explorer {
 public:
  /// Throws std::invalid_argument naming the bad field when `config` is invalid.
  explicit Explorer(const Config& config);
  ~Explorer();
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  /// One planning step from a depth image / point cloud (through the owned Perception) or from a
  /// Scan already in base_link at `pose_map`. `time_s` must not decrease.
  const ExplorerOutput& update(const DepthImageView& depth, const Pose2& pose_map, double time_s);
  const ExplorerOutput& update(const PointCloudView& cloud, const Pose2& pose_map, double time_s);
  const ExplorerOutput& update(const Scan& scan_base, const Pose2& pose_map, double time_s);

  /// One control tick: the wheel command for now (`time_s`), from the map pose at `pose_time_s`
  /// (the 2-argument form: a pose of now). Never drives on stale information: the command slows
  /// to zero as the last frame or the pose ages past its limit (ExplorerConfig), and a
  /// non-finite pose or time gives a zero command (no exception: a pose source can lose track).
  /// The command is always finite.
  WheelCommand control(const Pose2& pose_map, double time_s);
  WheelCommand control(const Pose2& pose_map, double pose_time_s, double time_s);
  const ControlOutput& last_control() const { return control_output_; }

  /// A person takes over (state Manual) / hands control back (state Exploring, re-plans at the
  /// next update; the stuck state and recovery are reset).
  void take_manual();
  void hand_back();
  /// Tell the explorer that SLAM corrected the pose (loop closure), if the pose source says so.
  void notify_pose_jump();

  /// Replaces the boundary V of the bounded space Q (map frame polygon; empty = none).
  void set_boundary(const std::vector<Vec2>& polygon_map);

  ExplorerState state() const { return output_.state; }
  StuckReason stuck_reason() const { return output_.stuck_reason; }
  const ExplorerOutput& output() const { return output_; }
  const std::vector<CoverageEntry>& coverage_stack() const { return coverage_stack_; }
  const ExploredGrid& explored() const { return grid_; }
  /// The last frame's scan (base_link at last_scan_pose()) and plan, for visualisation.
  const Scan& last_scan() const { return last_scan_; }
  const Pose2& last_scan_pose() const { return last_scan_pose_; }
  const PlanResult& last_plan() const;
  /// The grid path being followed while Travelling (map frame).
  const std::vector<Vec2>& travel_path() const;
  /// The global layer (frontier map, last target choice, failure memory), for inspection.
  const GlobalLayer& global_layer() const;
  std::size_t planning_steps() const { return planning_steps_; }

 private:
  // update() in parts: input checks, the frame's bookkeeping (jump, P, gains), the states that
  // do not plan (done, blind, stuck), the livelock watchdog, and one step per planning state.
  void check_update_input(const Scan& scan, const Pose2& pose_map, double time_s) const;
  void take_frame(const Scan& scan, const Pose2& pose_map, double time_s);
  bool settle_without_planning();
  const PlanResult& plan(const Scan& scan, const Pose2& pose_map);
  bool watchdog(const Pose2& pose_map, double time_s);
  void adopt(const PathFunction& phi, const Pose2& pose_map, double time_s);
  bool local_view_exhausted(double time_s) const;
  void step_exploring(const PlanResult& plan, const Scan& scan, const Pose2& pose_map,
                      double time_s);
  void step_recovering(const PlanResult& plan, const Pose2& pose_map, double time_s);
  void step_travelling(const PlanResult& plan, const Pose2& pose_map, double time_s);
  void resume_exploring(const PlanResult& plan, const Pose2& pose_map, double time_s);
  bool heading_into_seen_space(const PlanResult& plan, const Pose2& pose_map, double time_s);
  void remember_failure(const Vec2& target_map, double time_s);
  void ask_for_help(StuckReason reason, HelpCause cause, const Vec2& place_map, double time_s,
                    StuckReason remembered_as = StuckReason::kNone);
  void start_travel(const Pose2& pose_map, double time_s, bool after_recovery);
  void start_travel_nearest(const Pose2& pose_map, double time_s, bool after_recovery);
  void begin_trip(const std::vector<Vec2>& path_map, bool approaching, const Vec2& frontier_map,
                  const Pose2& pose_map, double time_s);
  // control() in parts: the tick's bookkeeping (jump, recovery turn), the safety filter's view,
  // the behaviour's wanted command, the filter and the stale-information scaling.
  double begin_tick(const Pose2& pose_map, double time_s);
  void gather_obstacles(const Pose2& pose_map);
  WheelCommand wanted_command(const Pose2& pose_map, double time_s, double dt_s, double turned_rad);
  WheelCommand make_safe(const WheelCommand& wanted, const Pose2& pose_map);
  WheelCommand apply_freshness(const WheelCommand& cmd, double pose_time_s, double time_s);
  void watch_progress(const WheelCommand& cmd, double time_s);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  ExplorerOutput output_;
  ControlOutput control_output_;
  std::vector<CoverageEntry> coverage_stack_;
  ExploredGrid grid_;
  Scan last_scan_;
  Pose2 last_scan_pose_;
  std::size_t planning_steps_ = 0;
};

}  // namespace rb5
