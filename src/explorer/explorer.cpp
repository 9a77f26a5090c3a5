// The explorer: paper Algorithm 1 as an object (see explorer.hpp for the behaviour).
#include "explorer/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "control/path_controller.hpp"
#include "explorer/frontier_search.hpp"
#include "explorer/recover_behaviour.hpp"
#include "explorer/travel_behaviour.hpp"
#include "global/global_layer.hpp"
#include "path/path_factory.hpp"
#include "perception/perception.hpp"
#include "planning/candidate_planner.hpp"
#include "safety/footprint_safety.hpp"

namespace rb5 {

const char* to_string(ExplorerState s) {
  switch (s) {
    case ExplorerState::kExploring:
      return "exploring";
    case ExplorerState::kRecovering:
      return "recovering";
    case ExplorerState::kTravelling:
      return "travelling";
    case ExplorerState::kStuck:
      return "stuck";
    case ExplorerState::kManual:
      return "manual";
    case ExplorerState::kDone:
      return "done";
  }
  return "?";
}

const char* to_string(StuckReason r) {
  switch (r) {
    case StuckReason::kNone:
      return "none";
    case StuckReason::kNoFeasiblePath:
      return "no feasible path";
    case StuckReason::kBlind:
      return "camera blind";
    case StuckReason::kNoReachableFrontier:
      return "no reachable frontier";
  }
  return "?";
}

const char* to_string(HelpCause c) {
  switch (c) {
    case HelpCause::kNone:
      return "none";
    case HelpCause::kHeldInPlace:
      return "held in place";
    case HelpCause::kNoProgress:
      return "no new area";
    case HelpCause::kUnseenFromApproach:
      return "frontier unreachable, unseen from the nearest cell";
    case HelpCause::kNoApproach:
      return "frontier unreachable, no cell to look from";
    case HelpCause::kNoWayOn:
      return "no way on after recovery";
    case HelpCause::kBlind:
      return "camera blind";
  }
  return "?";
}

namespace {

void require_finite(const Pose2& pose, double time_s, const char* where) {
  if (!pose.is_finite()) {
    throw std::invalid_argument(std::string(where) + ": pose_map is not finite (x " +
                                std::to_string(pose.x_m) + ", y " + std::to_string(pose.y_m) +
                                ", yaw " + std::to_string(pose.yaw_rad) + ")");
  }
  if (!std::isfinite(time_s)) {
    throw std::invalid_argument(std::string(where) + ": time_s is not finite");
  }
}

PathFunction transformed(const PathFunction& phi, const Pose2& t) {
  struct V {
    const Pose2& t;
    PathFunction operator()(LinePath l) const {
      l.point_map = t.to_parent(l.point_map);
      l.heading_rad = wrap_angle(l.heading_rad + t.yaw_rad);
      return l;
    }
    PathFunction operator()(CirclePath c) const {
      c.centre_map = t.to_parent(c.centre_map);
      return c;
    }
    PathFunction operator()(CubicPath k) const {
      k.origin_map = t.compose(k.origin_map);
      return k;
    }
  };
  return std::visit(V{t}, phi);
}

// The explored region P with the configured ray clearing.
ExploredGrid make_grid(const Vec2& centre_map, double size_m, const ExplorerConfig& e) {
  ExploredGrid grid(centre_map, size_m, e.grid_cell_m);
  grid.set_clearing(e.clear_from_m, e.clear_short_m);
  return grid;
}

// How much of the command information of this age may still drive: 1 up to `ramp_start_s`,
// falling linearly to 0 at `limit_s`, 0 beyond. An age more than the limit in the future is as
// bad (the clocks disagree).
double freshness(double age_s, double ramp_start_s, double limit_s) {
  if (age_s >= limit_s || age_s <= -limit_s) return 0.0;
  if (age_s <= ramp_start_s) return 1.0;
  return (limit_s - age_s) / (limit_s - ramp_start_s);
}

}  // namespace

namespace {

RecoverParams recover_params(const ExplorerConfig& e) {
  return {e.recovery_turn_rate_radps, e.recovery_turn_rad, e.recovery_backoff_m,
          e.recovery_backoff_speed_mps};
}

TravelParams travel_params(const Config& c) {
  const ExplorerConfig& e = c.explorer;
  TravelParams p;
  p.waypoint_tolerance_m = e.travel_waypoint_tolerance_m;
  p.aim_distance_m = e.travel_aim_distance_m;
  p.face_distance_m = e.travel_face_distance_m;
  p.progress_m = e.travel_progress_m;
  p.progress_timeout_s = e.travel_progress_timeout_s;
  p.safety_stop_timeout_s = e.travel_safety_stop_timeout_s;
  p.k_e = c.control.k_e_sharp;
  p.face = {e.recovery_turn_rate_radps, e.facing_tolerance_rad, e.approach_refused_turn_s};
  return p;
}

RobotBody robot_body(const Config& c) {
  RobotBody b;
  b.half_width_m = c.robot.half_width_m();
  b.stand_clearance_m = 0.5 * c.robot.length_m + c.control.stop_distance_m;
  b.body_clearance_m = c.robot.half_width_m() + c.explorer.body_clearance_margin_m;
  b.view_min_m = frontier_view_min_m(c);
  return b;
}

// A jump between two consecutive poses larger than the robot can drive in dt.
bool is_jump(const Pose2& a, const Pose2& b, double dt_s, const RobotConfig& robot,
             const ExplorerConfig& e) {
  const double dt = std::abs(dt_s);
  return (b.position() - a.position()).norm() > robot.max_speed_mps * dt + e.pose_jump_m ||
         std::abs(wrap_angle(b.yaw_rad - a.yaw_rad)) >
             robot.max_turn_rate_radps * dt + e.pose_jump_rad;
}

}  // namespace

struct Explorer::Impl {
  Config config;
  std::unique_ptr<Perception> perception;
  CandidatePlanner planner;
  PathController controller;
  FootprintSafety safety;  // the last scan's obstacles in the map frame, the tick's view
  GlobalLayer global;      // frontier map, target choice, global path, failure memory
  // global.enabled off: the nearest reachable frontier and what was given up, looked at, retried
  // and asked for (choose_frontier). Held targets (trips that never moved the robot) are
  // forgotten once it moved from held_at_map.
  FrontierSearchBuffers frontier_buffers;
  FrontierMemory frontiers;
  Vec2 held_at_map = Vec2::Zero();
  double view_min_m = 0.0;  // frontier_view_min_m: a look from nearer says nothing
  RecoverBehaviour recover;
  TravelBehaviour travel;

  std::vector<Vec2> memory_base;  // occupied cells of P near the robot, in base_link
  double blocked_since_s = -1.0;  // Exploring: since when the safety check holds the robot

  // Time and pose bookkeeping.
  bool have_pose = false;
  Pose2 last_pose;
  double last_time_s = 0.0;
  bool have_update = false;
  double last_update_s = 0.0;
  bool have_control = false;
  double last_control_s = 0.0;
  bool hold = true;  // stand still until the next planning step (start, jump, hand back, blind)

  // Exploration progress: (time, new area) over the exhaustion window.
  std::vector<std::pair<double, double>> gains;  // a few dozen entries; reused, no allocation
  double exploring_since_s = 0.0;  // start of the current exhaustion window (reset on hand back)
  int blind_frames = 0;
  double help_area_m2 = 0.0;  // explored area when the livelock watchdog last saw progress
  double help_since_s = -1.0;
  Vec2 help_from_map = Vec2::Zero();  // where the robot stood when that window started

  // Travelling.
  double travel_since_s = 0.0;
  Vec2 trip_from_map = Vec2::Zero();  // where the robot stood when the trip began
  bool recover_fully = false;   // the last trip failed (held): the next recovery is not cut short
  double stale_since_s = -1.0;  // Exploring: since when the chosen ends lead into seen space

  explicit Impl(const Config& c)
      : config(c),
        perception(std::make_unique<Perception>(c.perception, c.camera, c.robot)),
        planner(c.robot, c.planning),
        controller(c.robot, c.control),
        safety(footprint_safety_params(c.robot, c.control, c.explorer)),
        global(global_config_of(c), robot_body(c)),
        recover(recover_params(c.explorer)),
        travel(travel_params(c)) {
    memory_base.reserve(8192);
    gains.reserve(1024);
    frontier_buffers.skip_targets.reserve(256);
    frontier_buffers.skip_help.reserve(256);
    view_min_m = frontier_view_min_m(c);
  }
};

Explorer::Explorer(const Config& config) {
  validate(config);
  impl_ = std::make_unique<Impl>(config);
  coverage_stack_.reserve(4096);
  if (!config.explorer.boundary_map.empty()) set_boundary(config.explorer.boundary_map);
}

Explorer::~Explorer() = default;

const PlanResult& Explorer::last_plan() const {
  return impl_->planner.result();
}

const std::vector<Vec2>& Explorer::travel_path() const {
  return impl_->travel.path_map();
}

const GlobalLayer& Explorer::global_layer() const {
  return impl_->global;
}

void Explorer::set_boundary(const std::vector<Vec2>& polygon_map) {
  const ExplorerConfig& e = impl_->config.explorer;
  if (polygon_map.empty()) {
    grid_.set_boundary({});
    return;
  }
  if (grid_.empty()) {
    // Centre the grid on the boundary's bounding box, large enough to hold it.
    Vec2 lo = polygon_map.front(), hi = polygon_map.front();
    for (const Vec2& v : polygon_map) {
      if (!v.allFinite()) throw std::invalid_argument("explorer boundary: non-finite vertex");
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const double size = std::max(e.grid_size_m, (hi - lo).maxCoeff() + 10.0);
    grid_ = make_grid(0.5 * (lo + hi), size, e);
  }
  grid_.set_boundary(polygon_map, e.boundary_tolerance_m);
}

const ExplorerOutput& Explorer::update(const DepthImageView& depth, const Pose2& pose_map,
                                       double time_s) {
  require_finite(pose_map, time_s, "Explorer::update");
  return update(impl_->perception->update(depth), pose_map, time_s);
}

const ExplorerOutput& Explorer::update(const PointCloudView& cloud, const Pose2& pose_map,
                                       double time_s) {
  require_finite(pose_map, time_s, "Explorer::update");
  return update(impl_->perception->update(cloud), pose_map, time_s);
}

void Explorer::take_manual() {
  output_.state = ExplorerState::kManual;
  output_.stuck_reason = StuckReason::kNone;
}

void Explorer::hand_back() {
  output_.state = ExplorerState::kExploring;
  output_.stuck_reason = StuckReason::kNone;
  impl_->hold = true;
  impl_->gains.clear();
  impl_->blind_frames = 0;
  impl_->exploring_since_s = impl_->last_time_s;
  impl_->help_since_s = -1.0;
  impl_->stale_since_s = -1.0;
  impl_->travel.stop();
  impl_->frontiers.held.clear();           // driven out: those may be reachable now
  impl_->global.chooser().clear_target();  // from the new pose, choose afresh
}

void Explorer::notify_pose_jump() {
  impl_->hold = true;
  grid_.new_epoch();  // what P holds was placed with the error SLAM just removed
  impl_->global.on_pose_correction(Pose2{});  // the frontier map is rebuilt from P
}

// A target the robot set out for and did not reach or see: not chosen again at once.
void Explorer::remember_failure(const Vec2& target_map, double time_s) {
  if (!impl_->config.global.enabled) {
    impl_->frontiers.given_up.push_back(target_map);
    return;
  }
  impl_->global.memory().record(target_map, FailureKind::kApproachFailed, 0, time_s);
  impl_->global.chooser().clear_target();
}

// Line 6: a person is asked for help, remembered by place and reason (not asked again for the
// same thing: the target choice skips it, and the penalty keeps the robot from going back).
void Explorer::ask_for_help(StuckReason reason, HelpCause cause, const Vec2& place_map,
                            double time_s, StuckReason remembered_as) {
  Impl& m = *impl_;
  output_.state = ExplorerState::kStuck;
  output_.stuck_reason = reason;
  output_.help_cause = cause;
  m.hold = true;
  m.travel.stop();
  const StuckReason key = remembered_as == StuckReason::kNone ? reason : remembered_as;
  if (key == StuckReason::kNoReachableFrontier) m.frontiers.asked.push_back(place_map);
  m.global.memory().record(place_map, FailureKind::kHelpRequested, static_cast<int>(key), time_s);
  m.global.chooser().clear_target();
}

void Explorer::check_update_input(const Scan& scan, const Pose2& pose_map, double time_s) const {
  require_finite(pose_map, time_s, "Explorer::update");
  if (impl_->have_update && time_s < impl_->last_update_s) {
    throw std::invalid_argument("Explorer::update: time_s " + std::to_string(time_s) +
                                " is before the previous planning step's " +
                                std::to_string(impl_->last_update_s));
  }
  if (scan.free_space.observed.size() != scan.free_space.size()) {
    throw std::invalid_argument("Explorer::update: scan.free_space.observed has " +
                                std::to_string(scan.free_space.observed.size()) +
                                " bins, range_m has " + std::to_string(scan.free_space.size()));
  }
}

// The frame's bookkeeping: a SLAM jump, P (Line 10), the exhaustion window, the outputs.
void Explorer::take_frame(const Scan& scan, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  if (m.have_pose && is_jump(m.last_pose, pose_map, time_s - m.last_time_s, m.config.robot, e)) {
    // Loop closure: the kept obstacles follow the correction, the phi anchored to the stale pose
    // is dropped (this step plans afresh).
    const Pose2 correction = pose_map.compose(m.last_pose.inverse());
    m.safety.reanchor(correction);
    m.travel.reanchor(correction);
    m.global.on_pose_correction(correction);
    grid_.new_epoch();
  }
  if (grid_.empty()) grid_ = make_grid(pose_map.position(), e.grid_size_m, e);
  if (!m.have_update) m.exploring_since_s = time_s;
  m.have_update = true;
  m.last_update_s = time_s;
  m.have_pose = true;
  m.last_pose = pose_map;
  m.last_time_s = std::max(m.last_time_s, time_s);
  ++planning_steps_;

  last_scan_ = scan;
  last_scan_pose_ = pose_map;
  m.safety.set_scan(scan, pose_map);

  ExplorerOutput& out = output_;
  out.new_phi = false;
  out.new_area_m2 = 0.0;
  std::size_t observed = 0;
  for (bool b : scan.free_space.observed) observed += b ? 1 : 0;
  out.blind = scan.free_space.size() == 0 ||
              static_cast<double>(observed) <
                  e.min_observed_fraction * static_cast<double>(scan.free_space.size());
  if (!out.blind) {
    out.new_area_m2 = grid_.mark_scan(scan, pose_map);  // Line 10
    m.gains.emplace_back(time_s, grid_.last_gain_in_boundary_m2());
  }
  const auto stale = std::find_if(m.gains.begin(), m.gains.end(), [&](const auto& g) {
    return g.first >= time_s - e.exhausted_window_s;
  });
  m.gains.erase(m.gains.begin(), stale);
  // Frontier and clearance upkeep from the cells this frame (and the ticks since) changed.
  if (m.config.global.enabled) {
    m.global.update(grid_);
    out.frontier_cells = m.global.frontier().frontier_cells();
  }
  grid_.clear_changed();
  out.explored_area_m2 = grid_.explored_area_m2();
  out.coverage = grid_.boundary_coverage();
}

// The states that do not plan this step: manual, done (Line 2), blind, waiting for help. True
// when the step ends here.
bool Explorer::settle_without_planning() {
  Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  ExplorerOutput& out = output_;
  const ExplorerState state = out.state;
  if (state == ExplorerState::kManual || state == ExplorerState::kDone) return true;
  // Line 2: the bounded space is covered.
  if (!grid_.boundary().empty() && out.coverage >= e.done_coverage_fraction) {
    out.state = ExplorerState::kDone;
    m.hold = true;
    return true;
  }
  if (out.blind) {
    // No valid depth is never free space: stand still, ask for help if it lasts.
    m.hold = true;
    if (++m.blind_frames >= e.blind_frames_to_stuck && state != ExplorerState::kStuck) {
      out.state = ExplorerState::kStuck;
      out.stuck_reason = StuckReason::kBlind;
      out.help_cause = HelpCause::kBlind;
    }
    return true;
  }
  m.blind_frames = 0;
  if (state == ExplorerState::kStuck) {
    if (out.stuck_reason != StuckReason::kBlind) return true;  // waits for a person
    out.state = ExplorerState::kExploring;                     // the camera sees again
    out.stuck_reason = StuckReason::kNone;
  }
  return false;
}

// Lines 5-8 with the obstacles remembered in P near the robot (e.g. a door leaf that has left
// the view beside it).
const PlanResult& Explorer::plan(const Scan& scan, const Pose2& pose_map) {
  Impl& m = *impl_;
  m.memory_base.clear();
  const int r =
      static_cast<int>(std::ceil(m.config.explorer.planner_memory_radius_m / grid_.cell_m()));
  if (const auto c = grid_.index_of(pose_map.position())) {
    for (int iy = c->iy - r; iy <= c->iy + r; ++iy) {
      for (int ix = c->ix - r; ix <= c->ix + r; ++ix) {
        const GridIndex i{ix, iy};
        if (grid_.inside_bounds(i) && grid_.at(i) == CellState::kOccupied) {
          m.memory_base.push_back(pose_map.to_child(grid_.centre_of(i)));
        }
      }
    }
  }
  return m.planner.update(scan, pose_map, m.memory_base);
}

// Livelock watchdog: no new area for help_after_s, whatever the state machine is trying (e.g.
// turning back and forth at a passage the planner rejects): ask for help. True when the step
// ends here.
bool Explorer::watchdog(const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  ExplorerOutput& out = output_;
  if (out.explored_area_m2 > m.help_area_m2 + e.exhausted_min_gain_m2 || m.help_since_s < 0.0) {
    m.help_area_m2 = out.explored_area_m2;
    m.help_since_s = time_s;
    m.help_from_map = pose_map.position();
    return false;
  }
  if (time_s - m.help_since_s <= e.help_after_s) return false;
  const bool global = m.config.global.enabled;
  const bool asked_here =
      global && m.global.memory().help_requested(
                    pose_map.position(), static_cast<int>(StuckReason::kNoFeasiblePath), time_s);
  // Held in place the whole window (every command refused, e.g. by the safety filter): choosing
  // another target changes nothing, only a person can get the robot out.
  const bool held = (global || e.help_memory) &&
                    (pose_map.position() - m.help_from_map).norm() < e.travel_progress_m;
  if (!held &&
      ((out.state == ExplorerState::kTravelling && !m.travel.approaching()) || asked_here)) {
    // A long trip to a remembered frontier that has not paid off (or a person already helped
    // here for this): give that frontier up and choose again (another one, done, or help)
    // rather than ask for help straight away.
    remember_failure(out.target_map, time_s);
    m.help_since_s = time_s;
    m.help_from_map = pose_map.position();
    start_travel(pose_map, time_s, true);
    return true;
  }
  if (global) {
    // Where the robot could not go on, and the target that led it there: after the person's
    // help neither is the first choice again (no second request for the same thing).
    m.global.memory().record(pose_map.position(), FailureKind::kStuckHere, 0, time_s);
    if (out.state == ExplorerState::kTravelling) remember_failure(out.target_map, time_s);
  }
  ask_for_help(StuckReason::kNoFeasiblePath,
               held ? HelpCause::kHeldInPlace : HelpCause::kNoProgress, pose_map.position(),
               time_s);
  return true;
}

void Explorer::adopt(const PathFunction& phi, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  ExplorerOutput& out = output_;
  m.controller.set_path(phi, pose_map.position(), pose_map.heading());
  out.phi = phi;
  out.direction_sign = m.controller.direction_sign();
  out.k_e = m.controller.k_e();
  out.new_phi = true;
  coverage_stack_.push_back({time_s, phi, pose_map});  // Line 9
  m.hold = false;
}

bool Explorer::local_view_exhausted(double time_s) const {
  const Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  if (time_s - m.exploring_since_s < e.exhausted_window_s) return false;
  double gain = 0.0;
  for (const auto& g : m.gains) gain += g.second;
  return gain < e.exhausted_min_gain_m2;
}

const ExplorerOutput& Explorer::update(const Scan& scan, const Pose2& pose_map, double time_s) {
  check_update_input(scan, pose_map, time_s);
  take_frame(scan, pose_map, time_s);
  if (settle_without_planning()) return output_;
  const PlanResult& p = plan(scan, pose_map);  // Lines 5-8
  Impl& m = *impl_;
  // A trip the travel behaviour gave up (no progress, held by the safety filter): that frontier
  // is not tried again. A trip that never moved the robot says nothing about its target: the
  // place is the problem (the watchdog asks for help there). Blaming the targets gave up every
  // frontier around a held robot, one every 10.5 s (kth_50052750 seed 2 in a doorway;
  // hallway-loop seed 1 held at (1.0, 3.6) gave up two frontiers 20 m away), and then, with
  // nothing left untried, sent it to ask for them or ended exploration.
  // (Layer off without explorer.help_memory: every failed trip gives its target up, as main did.)
  const bool memory = m.config.global.enabled || m.config.explorer.help_memory;
  const bool moved_on_trip =
      (pose_map.position() - m.trip_from_map).norm() >= m.config.explorer.travel_progress_m;
  if (output_.state == ExplorerState::kTravelling &&
      m.travel.status() == BehaviourStatus::kFailed && (moved_on_trip || !memory)) {
    remember_failure(output_.target_map, time_s);
  } else if (output_.state == ExplorerState::kTravelling &&
             m.travel.status() == BehaviourStatus::kFailed && !m.config.global.enabled) {
    m.frontiers.held.push_back(output_.target_map);
    m.held_at_map = m.trip_from_map;
  }
  if (watchdog(pose_map, time_s)) return output_;
  switch (output_.state) {
    case ExplorerState::kExploring:
      step_exploring(p, scan, pose_map, time_s);
      break;
    case ExplorerState::kRecovering:
      step_recovering(p, pose_map, time_s);
      break;
    case ExplorerState::kTravelling:
      step_travelling(p, pose_map, time_s);
      break;
    default:
      break;
  }
  return output_;
}

void Explorer::step_exploring(const PlanResult& plan, const Scan& scan, const Pose2& pose_map,
                              double time_s) {
  Impl& m = *impl_;
  const bool blocked =
      m.blocked_since_s >= 0.0 && time_s - m.blocked_since_s > m.config.explorer.blocked_recovery_s;
  if (!plan.stuck && !blocked) {
    m.recover_fully = false;
    adopt(plan.phi, pose_map, time_s);
    if (local_view_exhausted(time_s) ||
        (m.config.global.enabled && heading_into_seen_space(plan, pose_map, time_s))) {
      start_travel(pose_map, time_s, false);
    }
    return;
  }
  // Line 6: no feasible candidate (or the safety check has held the robot for a while).
  // Recover before asking for help, turning towards the side with more free space.
  m.blocked_since_s = -1.0;
  output_.state = ExplorerState::kRecovering;
  double left = 0.0, right = 0.0;
  const FreeSpaceProfile& f = scan.free_space;
  for (std::size_t k = 0; k < f.size(); ++k) (f.bearing_of(k) > 0 ? left : right) += f.range_m[k];
  m.recover.start(left >= right ? 1.0 : -1.0);
  m.hold = false;
}

void Explorer::step_recovering(const PlanResult& plan, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  if (!plan.stuck && !plan.fallback && !local_view_exhausted(time_s)) {
    output_.state = ExplorerState::kExploring;
    adopt(plan.phi, pose_map, time_s);
  } else if (m.recover.status() != BehaviourStatus::kRunning ||
             (local_view_exhausted(time_s) && !m.recover_fully)) {
    // An exhausted view usually hands over at once; after a trip that could not move the robot
    // the recovery runs to its end (its back-off is then the only way out: hallway-loop's door
    // leaf held the robot 80 s, recovery cut short and travel failing in turn, until it asked).
    m.recover_fully = false;
    start_travel(pose_map, time_s, true);
  }
}

// Stuck in the open: the local planner's chosen ends have led into space already seen (no
// frontier of P near them) for global.stale_view_s: hand over to the global layer now, not after
// help_after_s.
bool Explorer::heading_into_seen_space(const PlanResult& plan, const Pose2& pose_map,
                                       double time_s) {
  Impl& m = *impl_;
  const GlobalConfig& g = m.config.global;
  if (plan.stuck || plan.chosen_index >= plan.candidates.size()) return false;
  const Vec2 end_map = pose_map.to_parent(plan.candidates[plan.chosen_index].end_base);
  if (m.global.frontier().any_within(end_map, g.stale_view_radius_m)) {
    m.stale_since_s = -1.0;
    return false;
  }
  if (m.stale_since_s < 0.0) m.stale_since_s = time_s;
  return time_s - m.stale_since_s >= g.stale_view_s;
}

// Back to the local planner after a trip (a new exhaustion window).
void Explorer::resume_exploring(const PlanResult& plan, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  m.stale_since_s = -1.0;
  m.travel.stop();
  output_.state = ExplorerState::kExploring;
  m.exploring_since_s = time_s;
  m.gains.clear();
  if (!plan.stuck) adopt(plan.phi, pose_map, time_s);
}

void Explorer::step_travelling(const PlanResult& plan, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  ExplorerOutput& out = output_;
  TravelBehaviour& travel = m.travel;
  const bool timed_out = time_s - m.travel_since_s > e.travel_timeout_s;
  const auto target = grid_.index_of(out.target_map);
  const bool seen = !target || !grid_.is_frontier(*target);
  if (timed_out || (travel.facing() && !seen)) remember_failure(out.target_map, time_s);
  if (travel.facing() && !seen && !m.config.global.enabled) {
    // Faced from where the camera sees it and still unseen: really tried (done may count it).
    const Vec2 frontier = travel.approaching() ? travel.frontier_map() : out.target_map;
    if ((frontier - pose_map.position()).norm() >= m.view_min_m) {
      m.frontiers.looked.push_back(frontier);
    }
  }
  const bool arrived = travel.status() != BehaviourStatus::kRunning;
  const bool at_approach_cell =
      travel.approaching() && !timed_out &&
      (out.target_map - pose_map.position()).norm() < e.approach_arrival_m;
  // At the approach cell, looking at the frontier, or the trip there failed (held, no progress):
  // decide now rather than wait for a look that will not come.
  if (at_approach_cell && (travel.facing() || travel.status() == BehaviourStatus::kFailed)) {
    // As near as the planner's clearance allows to the frontier it cannot reach, and looking
    // at it: if it is still unseen, ask for help; if this view saw it, carry on.
    const auto f = grid_.index_of(travel.frontier_map());
    if (f && grid_.is_frontier(*f)) {
      // Shown as before (no feasible path on from here), remembered as the frontier that no
      // path reaches: the target choice does not ask for it again.
      ask_for_help(StuckReason::kNoFeasiblePath, HelpCause::kUnseenFromApproach,
                   travel.frontier_map(), time_s, StuckReason::kNoReachableFrontier);
    } else {
      resume_exploring(plan, pose_map, time_s);
    }
    return;
  }
  m.hold = false;  // keep following the (re-anchored) path after a pose jump
  if (at_approach_cell && arrived) return;  // still turning to look at the frontier (control())
  if (timed_out || (seen && !travel.approaching()) || arrived) {
    m.recover_fully = m.config.global.enabled && travel.status() == BehaviourStatus::kFailed;
    resume_exploring(plan, pose_map, time_s);
  }
}

// Hand-over to the global layer: the next frontier by information against travel along the grid
// path (with hysteresis and the failure memory), the path there, or help, or done (Line 2).
void Explorer::start_travel(const Pose2& pose_map, double time_s, bool after_recovery) {
  Impl& m = *impl_;
  ExplorerOutput& out = output_;
  if (!m.config.global.enabled) {
    start_travel_nearest(pose_map, time_s, after_recovery);
    return;
  }
  m.stale_since_s = -1.0;
  const TargetChoice& choice = m.global.choose(grid_, pose_map.position(), time_s,
                                               static_cast<int>(StuckReason::kNoReachableFrontier));
  const std::vector<Vec2>& path = m.global.path_map();
  const bool approaching = choice.kind == ChoiceKind::kHelpNeeded && choice.has_approach;
  // kRetry: only given-up frontiers are left within reach (and a person was asked for them, or
  // they are too small to ask for): not done, go again; each failure is remembered again.
  const bool go = choice.kind == ChoiceKind::kTarget || choice.kind == ChoiceKind::kRetry;
  if (go || approaching) {
    out.target_map = approaching ? choice.approach_map : choice.target_map;
    begin_trip(path, approaching, choice.target_map, pose_map, time_s);
    return;
  }
  m.travel.start(path, out.target_map, false, choice.target_map, pose_map, time_s);
  m.hold = true;
  if (choice.kind == ChoiceKind::kNothingLeft) {
    // Line 2: no frontier within reach, fresh or given up, and none a person could help with.
    out.state = ExplorerState::kDone;
    return;
  }
  // Line 6: a frontier only a person can get the robot to (no cell to look at it from), or no
  // way on after recovery.
  ask_for_help(after_recovery ? StuckReason::kNoFeasiblePath : StuckReason::kNoReachableFrontier,
               after_recovery ? HelpCause::kNoWayOn : HelpCause::kNoApproach, choice.target_map,
               time_s, StuckReason::kNoReachableFrontier);
}

// global.enabled off: the nearest reachable frontier (choose_frontier: fresh, else help, else a
// given-up one once more), or done when none is left that the robot could still see.
void Explorer::start_travel_nearest(const Pose2& pose_map, double time_s, bool after_recovery) {
  Impl& m = *impl_;
  ExplorerOutput& out = output_;
  if ((pose_map.position() - m.held_at_map).norm() >= m.config.explorer.travel_progress_m) {
    m.frontiers.held.clear();  // it moved: the targets it was held from count again
  }
  bool retry = false;
  const FrontierTarget found =
      m.config.explorer.help_memory
          ? choose_frontier(grid_, pose_map, m.config, m.frontiers, m.frontier_buffers, retry)
          : find_frontier(grid_, pose_map, m.config, m.frontiers.given_up, m.frontier_buffers);
  if (retry) m.frontiers.retried.push_back(found.target_map);
  out.frontier_cells = found.reachable_frontier_cells;
  const bool approaching = !found.found && found.approach_found;
  if (found.found || approaching) {
    out.target_map = found.found ? found.target_map : found.approach_map;
    begin_trip(found.path_map, approaching, found.frontier_map, pose_map, time_s);
    return;
  }
  m.travel.start({}, out.target_map, false, found.frontier_map, pose_map, time_s);
  m.hold = true;
  if (!found.real_frontier) {
    out.state = ExplorerState::kDone;  // Line 2: nothing left to see that is within reach
    return;
  }
  // Line 6: a frontier is left that no reachable cell looks at (remembered: not asked twice).
  ask_for_help(after_recovery ? StuckReason::kNoFeasiblePath : StuckReason::kNoReachableFrontier,
               after_recovery ? HelpCause::kNoWayOn : HelpCause::kNoApproach, found.frontier_map,
               time_s, StuckReason::kNoReachableFrontier);
}

// Travelling to out.target_map along `path_map` (the first leg a line from the robot).
void Explorer::begin_trip(const std::vector<Vec2>& path_map, bool approaching,
                          const Vec2& frontier_map, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  ExplorerOutput& out = output_;
  out.state = ExplorerState::kTravelling;
  m.travel.start(path_map, out.target_map, approaching, frontier_map, pose_map, time_s);
  m.travel_since_s = time_s;
  m.trip_from_map = pose_map.position();
  m.hold = false;
  if (!path_map.empty()) {
    const PathFunction line = make_line(pose_map.position(), path_map.front());
    m.controller.set_path(line, 1.0, m.config.control.k_e_normal);
    out.phi = line;
    out.direction_sign = 1.0;
    out.k_e = m.config.control.k_e_normal;
  }
}

WheelCommand Explorer::control(const Pose2& pose_map, double time_s) {
  return control(pose_map, time_s, time_s);
}

// The tick's bookkeeping: a SLAM jump (re-anchor, hold), the time and pose. Returns the yaw
// turned since the previous tick (recovery counts its turn).
double Explorer::begin_tick(const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  ControlOutput& out = control_output_;
  if (m.have_pose &&
      is_jump(m.last_pose, pose_map, time_s - m.last_time_s, m.config.robot, m.config.explorer)) {
    out.pose_jump = true;
    const Pose2 correction = pose_map.compose(m.last_pose.inverse());
    m.safety.reanchor(correction);
    m.travel.reanchor(correction);
    m.global.on_pose_correction(correction);
    grid_.new_epoch();
    if (m.controller.has_path()) {
      m.controller.set_path(transformed(m.controller.path(), correction),
                            m.controller.direction_sign(), m.controller.k_e());
    }
    m.hold = true;  // re-plan at the next planning step rather than track a stale phi
  }
  const double turned =
      m.have_pose ? std::abs(wrap_angle(pose_map.yaw_rad - m.last_pose.yaw_rad)) : 0.0;
  m.have_control = true;
  m.last_control_s = time_s;
  m.have_pose = true;
  m.last_pose = pose_map;
  m.last_time_s = std::max(m.last_time_s, time_s);
  return turned;
}

// What the safety filter respects this tick: the last scan's points and the occupied cells of P
// nearby, the never-seen cells a turn or back-off sweeps; and the free distance ahead.
void Explorer::gather_obstacles(const Pose2& pose_map) {
  Impl& m = *impl_;
  const RobotConfig& robot = m.config.robot;
  // The robot stands here: its footprint is free (a trail of known free cells as it drives),
  // shrunk by a cell so that pose drift does not mark free cells beyond a wall beside it.
  if (!grid_.empty()) {
    grid_.mark_footprint_free(pose_map, 0.5 * robot.length_m - grid_.cell_m(),
                              robot.half_width_m() - grid_.cell_m());
  }
  m.safety.gather(pose_map, grid_);
  control_output_.obstacle_ahead_m =
      m.safety.obstacle_ahead_m(pose_map, m.config.control.footprint_margin_m);
}

// The wanted command of the state's behaviour (before the safety filter).
WheelCommand Explorer::wanted_command(const Pose2& pose_map, double time_s, double dt_s,
                                      double turned_rad) {
  Impl& m = *impl_;
  const double ahead = control_output_.obstacle_ahead_m;
  switch (output_.state) {
    case ExplorerState::kExploring:
      if (m.hold) return {};
      return m.controller.update({pose_map, dt_s, ahead}).command;
    case ExplorerState::kTravelling:
      if (m.hold) return {};
      return m.travel.step(pose_map, time_s, dt_s, ahead, m.controller);
    case ExplorerState::kRecovering:
      return m.recover.step(pose_map, turned_rad);
    default:
      return {};  // stuck, manual, done: stand still
  }
}

// The safety filter: the nearest safe command (recovering: none, the behaviour chooses).
WheelCommand Explorer::make_safe(const WheelCommand& wanted, const Pose2& pose_map) {
  Impl& m = *impl_;
  const bool recovering = output_.state == ExplorerState::kRecovering;
  const SafetyVerdict v = m.safety.filter(wanted, pose_map, !recovering);
  control_output_.safety_stop = v.stopped;
  control_output_.safety_held =
      v.stopped && v.command.linear_mps == 0.0 && v.command.angular_radps == 0.0;
  if (v.stopped && recovering) m.recover.refused(pose_map);
  return v.command;
}

// Stale information: slow down to a stop as the frame or the pose ages past its limit.
WheelCommand Explorer::apply_freshness(const WheelCommand& cmd, double pose_time_s, double time_s) {
  const Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  ControlOutput& out = control_output_;
  out.frame_age_s = m.have_update ? time_s - m.last_update_s : 0.0;
  out.pose_age_s = time_s - pose_time_s;
  const double frame_limit_s = e.planning_period_s + e.frame_age_margin_s;
  out.freshness =
      std::min(m.have_update ? freshness(out.frame_age_s, e.planning_period_s, frame_limit_s) : 1.0,
               freshness(out.pose_age_s, 0.5 * e.max_pose_age_s, e.max_pose_age_s));
  WheelCommand c{cmd.linear_mps * out.freshness, cmd.angular_radps * out.freshness};
  if (!std::isfinite(c.linear_mps) || !std::isfinite(c.angular_radps)) c = WheelCommand{};
  return c;
}

// Standing still while exploring (held by the safety check or by an obstacle under the stop
// distance): after blocked_recovery_s the next planning step starts a recovery. Ticks slowed by
// stale information neither start nor end that wait (no recovery for a late frame). Travelling
// counts the ticks the safety filter held the robot.
void Explorer::watch_progress(const WheelCommand& cmd, double time_s) {
  Impl& m = *impl_;
  const ControlOutput& out = control_output_;
  if (output_.state == ExplorerState::kExploring && !m.hold && out.freshness >= 1.0) {
    const bool stalled = std::abs(cmd.linear_mps) < 1e-3 && std::abs(cmd.angular_radps) < 0.05;
    if (!stalled) {
      m.blocked_since_s = -1.0;
    } else if (m.blocked_since_s < 0.0) {
      m.blocked_since_s = time_s;
    }
  }
  // With moving substitutes for a refused turn (room-making, turning arcs), a trip counts the
  // ticks it is held, not those merely changed (it moves, turning or making room); without them,
  // every changed tick (as before the keys).
  if (output_.state == ExplorerState::kTravelling) {
    const ExplorerConfig& e = m.config.explorer;
    const bool moves_instead = e.safety_room_max_m > 0.0 || e.safety_arc_radius_m > 0.0;
    m.travel.filtered(moves_instead ? out.safety_held : out.safety_stop, time_s);
  }
}

WheelCommand Explorer::control(const Pose2& pose_map, double pose_time_s, double time_s) {
  Impl& m = *impl_;
  if (!pose_map.is_finite() || !std::isfinite(pose_time_s) || !std::isfinite(time_s)) {
    // A pose source that lost track: stand still, keep every state as it was.
    control_output_ = ControlOutput{};
    control_output_.invalid_input = true;
    control_output_.freshness = 0.0;
    return {};
  }
  if (m.have_control && time_s < m.last_control_s) {
    throw std::invalid_argument("Explorer::control: time_s " + std::to_string(time_s) +
                                " is before the previous tick's " +
                                std::to_string(m.last_control_s));
  }
  control_output_ = ControlOutput{};
  const double dt = m.have_control ? std::clamp(time_s - m.last_control_s, 0.0,
                                                m.config.explorer.max_control_dt_s)
                                   : 0.0;
  const double turned = begin_tick(pose_map, time_s);
  gather_obstacles(pose_map);
  WheelCommand cmd = wanted_command(pose_map, time_s, dt, turned);
  cmd = saturate_skid_steer(cmd, m.config.robot, m.config.control.track_width_m);
  cmd = make_safe(cmd, pose_map);
  cmd = apply_freshness(cmd, pose_time_s, time_s);
  watch_progress(cmd, time_s);
  control_output_.command = cmd;
  return cmd;
}

}  // namespace rb5
