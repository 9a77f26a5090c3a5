// The explorer: paper Algorithm 1 as an object (see explorer.hpp for the behaviour).
#include "explorer/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "control/path_controller.hpp"
#include "path/path_factory.hpp"
#include "perception/perception.hpp"
#include "planning/candidate_planner.hpp"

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

// Signed distance from a point (base_link) to the footprint rectangle: negative inside, by how
// deep the point is (a cell of P that pose drift has put under the robot).
double footprint_distance(const Vec2& q, double half_length, double half_width) {
  const double ex = std::abs(q.x()) - half_length, ey = std::abs(q.y()) - half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  return std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
}

}  // namespace

struct Explorer::Impl {
  enum class RecoveryPhase { kTurn, kBackoff, kFinished };

  Config config;
  std::unique_ptr<Perception> perception;
  CandidatePlanner planner;
  PathController controller;
  double clearance_m;  // half width + planning margin

  // Obstacles of the last scan in the map frame, and nearby map obstacles (reused buffers).
  std::vector<Vec2> obstacles_map;
  std::vector<Vec2> nearby_map;
  std::vector<Vec2> unknown_map;  // never-seen cells of P around the robot (sweep check)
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

  // Recovery.
  RecoveryPhase phase = RecoveryPhase::kTurn;
  double turned_rad = 0.0;
  double turn_sign = 1.0;
  bool backed_off = false;
  Vec2 backoff_start = Vec2::Zero();

  // Exploration progress: (time, new area) over the exhaustion window.
  std::vector<std::pair<double, double>> gains;  // a few dozen entries; reused, no allocation
  double exploring_since_s = 0.0;  // start of the current exhaustion window (reset on hand back)
  bool approaching = false;        // Travelling towards an unreachable frontier, then Stuck
  Vec2 approach_frontier_map = Vec2::Zero();  // that frontier: faced before asking for help
  int blind_frames = 0;
  double help_area_m2 = 0.0;  // explored area when the livelock watchdog last saw progress
  double help_since_s = -1.0;

  // Travelling.
  std::size_t waypoint = 0;
  double travel_since_s = 0.0;
  Vec2 progress_map = Vec2::Zero();  // where the robot was when it last made 0.3 m of progress
  double progress_s = 0.0;
  bool facing_target = false;  // Travelling: near the frontier and facing it
  double safety_stopped_since_s = -1.0;
  std::vector<Vec2> blacklist;

  // Frontier search buffers (bounding box of the touched cells).
  std::vector<float> clearance;
  std::vector<int> parent;
  std::vector<float> cost;
  std::vector<int> queue;
  std::vector<int> reached;  // cells reachable with the planning clearance (approach search)
  std::vector<int> cluster;  // frontier cluster size test

  explicit Impl(const Config& c)
      : config(c),
        perception(std::make_unique<Perception>(c.perception, c.camera, c.robot)),
        planner(c.robot, c.planning),
        controller(c.robot, c.control),
        clearance_m(c.robot.half_width_m() + c.planning.safety_margin_m) {
    obstacles_map.reserve(4096);
    nearby_map.reserve(4096);
    unknown_map.reserve(1024);
    memory_base.reserve(8192);
    gains.reserve(1024);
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
  travel_path_.clear();
}

void Explorer::notify_pose_jump() {
  impl_->hold = true;
  grid_.new_epoch();  // what P holds was placed with the error SLAM just removed
}

namespace {

// A jump between two consecutive poses larger than the robot can drive in dt.
bool is_jump(const Pose2& a, const Pose2& b, double dt_s, const RobotConfig& robot,
             const ExplorerConfig& e) {
  const double dt = std::abs(dt_s);
  return (b.position() - a.position()).norm() > robot.max_speed_mps * dt + e.pose_jump_m ||
         std::abs(wrap_angle(b.yaw_rad - a.yaw_rad)) >
             robot.max_turn_rate_radps * dt + e.pose_jump_rad;
}

}  // namespace

// Re-anchors everything kept in the map frame by the correction a SLAM jump applied.
static void reanchor(const Pose2& correction, std::vector<Vec2>& points, std::vector<Vec2>& path) {
  for (Vec2& p : points) p = correction.to_parent(p);
  for (Vec2& p : path) p = correction.to_parent(p);
}

const ExplorerOutput& Explorer::update(const Scan& scan, const Pose2& pose_map, double time_s) {
  Impl& m = *impl_;
  require_finite(pose_map, time_s, "Explorer::update");
  if (m.have_update && time_s < m.last_update_s) {
    throw std::invalid_argument("Explorer::update: time_s " + std::to_string(time_s) +
                                " is before the previous planning step's " +
                                std::to_string(m.last_update_s));
  }
  if (scan.free_space.observed.size() != scan.free_space.size()) {
    throw std::invalid_argument("Explorer::update: scan.free_space.observed has " +
                                std::to_string(scan.free_space.observed.size()) +
                                " bins, range_m has " + std::to_string(scan.free_space.size()));
  }
  const ExplorerConfig& e = m.config.explorer;
  if (m.have_pose && is_jump(m.last_pose, pose_map, time_s - m.last_time_s, m.config.robot, e)) {
    // Loop closure: the kept obstacles follow the correction, the phi anchored to the stale pose
    // is dropped (this step plans afresh).
    reanchor(pose_map.compose(m.last_pose.inverse()), m.obstacles_map, travel_path_);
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
  m.obstacles_map.clear();
  for (const ScanPoint& p : scan.points)
    m.obstacles_map.push_back(pose_map.to_parent(p.point_base));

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
  out.explored_area_m2 = grid_.explored_area_m2();
  out.coverage = grid_.boundary_coverage();

  const ExplorerState state = out.state;
  if (state == ExplorerState::kManual || state == ExplorerState::kDone) return out;

  // Line 2: the bounded space is covered.
  if (!grid_.boundary().empty() && out.coverage >= e.done_coverage_fraction) {
    out.state = ExplorerState::kDone;
    m.hold = true;
    return out;
  }

  if (out.blind) {
    // No valid depth is never free space: stand still, ask for help if it lasts.
    m.hold = true;
    if (++m.blind_frames >= e.blind_frames_to_stuck && state != ExplorerState::kStuck) {
      out.state = ExplorerState::kStuck;
      out.stuck_reason = StuckReason::kBlind;
    }
    return out;
  }
  m.blind_frames = 0;
  if (state == ExplorerState::kStuck) {
    if (out.stuck_reason != StuckReason::kBlind) return out;  // waits for a person
    out.state = ExplorerState::kExploring;                    // the camera sees again
    out.stuck_reason = StuckReason::kNone;
  }

  // Obstacles remembered in P near the robot (e.g. a door leaf that has left the view beside it).
  m.memory_base.clear();
  {
    const int r = static_cast<int>(std::ceil(3.5 / grid_.cell_m()));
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
  }
  const PlanResult& plan = m.planner.update(scan, pose_map, m.memory_base);  // Lines 5-8

  // Livelock watchdog: no new area for help_after_s, whatever the state machine is trying (e.g.
  // turning back and forth at a passage the planner rejects): ask for help.
  if (out.explored_area_m2 > m.help_area_m2 + e.exhausted_min_gain_m2 || m.help_since_s < 0.0) {
    m.help_area_m2 = out.explored_area_m2;
    m.help_since_s = time_s;
  } else if (time_s - m.help_since_s > e.help_after_s) {
    if (out.state == ExplorerState::kTravelling && !m.approaching) {
      // A long trip to a remembered frontier that has not paid off: give that frontier up and
      // choose again (another one, done, or help) rather than ask for help straight away.
      m.blacklist.push_back(out.target_map);
      m.help_since_s = time_s;
      start_travel(pose_map, time_s, true);
      return out;
    }
    out.state = ExplorerState::kStuck;
    out.stuck_reason = StuckReason::kNoFeasiblePath;
    m.hold = true;
    travel_path_.clear();
    return out;
  }
  const auto adopt = [&](const PathFunction& phi) {
    m.controller.set_path(phi, pose_map.position(), pose_map.heading());
    out.phi = phi;
    out.direction_sign = m.controller.direction_sign();
    out.k_e = m.controller.k_e();
    out.new_phi = true;
    coverage_stack_.push_back({time_s, phi, pose_map});  // Line 9
    m.hold = false;
  };
  const auto local_view_exhausted = [&]() {
    if (time_s - m.exploring_since_s < e.exhausted_window_s) return false;
    double gain = 0.0;
    for (const auto& g : m.gains) gain += g.second;
    return gain < e.exhausted_min_gain_m2;
  };

  switch (out.state) {
    case ExplorerState::kExploring: {
      const bool blocked = m.blocked_since_s >= 0.0 && time_s - m.blocked_since_s > 3.0;
      if (!plan.stuck && !blocked) {
        adopt(plan.phi);
        if (local_view_exhausted()) start_travel(pose_map, time_s, false);
      } else {
        // Line 6: no feasible candidate (or the safety check has held the robot for a while).
        // Recover before asking for help.
        m.blocked_since_s = -1.0;
        out.state = ExplorerState::kRecovering;
        m.phase = Impl::RecoveryPhase::kTurn;
        m.turned_rad = 0.0;
        m.backed_off = false;
        double left = 0.0, right = 0.0;
        const FreeSpaceProfile& f = scan.free_space;
        for (std::size_t k = 0; k < f.size(); ++k)
          (f.bearing_of(k) > 0 ? left : right) += f.range_m[k];
        m.turn_sign = left >= right ? 1.0 : -1.0;
        m.hold = false;
      }
      break;
    }
    case ExplorerState::kRecovering: {
      if (!plan.stuck && !plan.fallback && !local_view_exhausted()) {
        out.state = ExplorerState::kExploring;
        adopt(plan.phi);
      } else if (m.phase == Impl::RecoveryPhase::kFinished || local_view_exhausted()) {
        start_travel(pose_map, time_s, true);
      }
      break;
    }
    case ExplorerState::kTravelling: {
      const bool timed_out = time_s - m.travel_since_s > e.travel_timeout_s;
      const auto target = grid_.index_of(out.target_map);
      const bool seen = !target || !grid_.is_frontier(*target);
      if (timed_out) m.blacklist.push_back(out.target_map);
      if (m.facing_target && !seen) m.blacklist.push_back(out.target_map);
      const bool arrived =
          m.facing_target || travel_path_.empty() || m.waypoint >= travel_path_.size();
      if (m.approaching && m.facing_target && !timed_out &&
          (out.target_map - pose_map.position()).norm() < 1.0) {
        // As near as the planner's clearance allows to the frontier it cannot reach, and looking
        // at it: if it is still unseen, ask for help; if this view saw it, carry on.
        const auto f = grid_.index_of(m.approach_frontier_map);
        travel_path_.clear();
        if (f && grid_.is_frontier(*f)) {
          out.state = ExplorerState::kStuck;
          out.stuck_reason = StuckReason::kNoFeasiblePath;
          m.hold = true;
        } else {
          out.state = ExplorerState::kExploring;
          m.exploring_since_s = time_s;
          m.gains.clear();
          if (!plan.stuck) adopt(plan.phi);
        }
        break;
      }
      m.hold = false;  // keep following the (re-anchored) path after a pose jump
      if (m.approaching && arrived && !timed_out &&
          (out.target_map - pose_map.position()).norm() < 1.0) {
        break;  // at the approach cell, still turning to look at the frontier (control())
      }
      if (timed_out || (seen && !m.approaching) || arrived) {
        travel_path_.clear();
        out.state = ExplorerState::kExploring;
        m.exploring_since_s = time_s;
        m.gains.clear();
        if (!plan.stuck) adopt(plan.phi);
      }
      break;
    }
    default:
      break;
  }
  return out;
}

void Explorer::start_travel(const Pose2& pose_map, double time_s, bool after_recovery) {
  Impl& m = *impl_;
  ExplorerOutput& out = output_;
  const FrontierSearch found = find_frontier(pose_map);
  out.frontier_cells = found.reachable_frontier_cells;
  m.approaching = !found.found && found.approach_found;
  m.approach_frontier_map = found.frontier_map;
  if (found.found || m.approaching) {
    out.state = ExplorerState::kTravelling;
    out.target_map = found.found ? found.target_map : found.approach_map;
    m.waypoint = 0;
    m.facing_target = false;
    m.travel_since_s = time_s;
    m.progress_map = pose_map.position();
    m.progress_s = time_s;
    m.safety_stopped_since_s = -1.0;
    m.hold = false;
    if (!travel_path_.empty()) {
      const PathFunction line = make_line(pose_map.position(), travel_path_.front());
      m.controller.set_path(line, 1.0, m.config.control.k_e_normal);
      out.phi = line;
      out.direction_sign = 1.0;
      out.k_e = m.config.control.k_e_normal;
    }
    return;
  }
  if (!found.real_frontier) {
    out.state = ExplorerState::kDone;  // Line 2: nothing left to see that is within reach
    m.hold = true;
    return;
  }
  if (after_recovery) {
    out.state = ExplorerState::kStuck;  // Line 6: ask a person for help
    out.stuck_reason = StuckReason::kNoFeasiblePath;
    m.hold = true;
  } else {
    // Frontiers remain but none is reachable by the planner's clearance: ask for help.
    out.state = ExplorerState::kStuck;
    out.stuck_reason = StuckReason::kNoReachableFrontier;
    m.hold = true;
  }
}

Explorer::FrontierSearch Explorer::find_frontier(const Pose2& pose_map) {
  Impl& m = *impl_;
  const ExplorerConfig& e = m.config.explorer;
  FrontierSearch result;
  travel_path_.clear();
  if (grid_.empty() || grid_.touched_min().ix > grid_.touched_max().ix) return result;
  const GridIndex lo{std::max(0, grid_.touched_min().ix - 1),
                     std::max(0, grid_.touched_min().iy - 1)};
  const GridIndex hi{std::min(grid_.width() - 1, grid_.touched_max().ix + 1),
                     std::min(grid_.height() - 1, grid_.touched_max().iy + 1)};
  const int w = hi.ix - lo.ix + 1, h = hi.iy - lo.iy + 1;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const double cell = grid_.cell_m();
  const auto local = [&](int ix, int iy) {
    return static_cast<std::size_t>(iy - lo.iy) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(ix - lo.ix);
  };

  // Distance to the nearest occupied cell, up to the planning clearance (brute-force inflation).
  m.clearance.assign(n, std::numeric_limits<float>::infinity());
  const int r_cells = static_cast<int>(std::ceil(1.0 / cell)) + 1;  // clearance known up to 1 m
  for (int iy = lo.iy; iy <= hi.iy; ++iy) {
    for (int ix = lo.ix; ix <= hi.ix; ++ix) {
      if (grid_.at(GridIndex{ix, iy}) != CellState::kOccupied) continue;
      for (int dy = -r_cells; dy <= r_cells; ++dy) {
        for (int dx = -r_cells; dx <= r_cells; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < lo.ix || jy < lo.iy || jx > hi.ix || jy > hi.iy) continue;
          float& c = m.clearance[local(jx, jy)];
          c = std::min(c, static_cast<float>(cell * std::hypot(dx, dy)));
        }
      }
    }
  }
  const double half_width = m.config.robot.half_width_m();
  // A real frontier: a frontier cell the robot's body fits at (the margin aside), in a cluster.
  const auto real_frontier = [&](int ix, int iy) {
    if (!grid_.is_frontier(GridIndex{ix, iy}) ||
        static_cast<double>(m.clearance[local(ix, iy)]) <= half_width + e.body_clearance_margin_m) {
      return false;
    }
    int neighbours = 0;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < lo.ix || jy < lo.iy || jx > hi.ix || jy > hi.iy) continue;
        neighbours += grid_.is_frontier(GridIndex{jx, jy}) ? 1 : 0;
      }
    }
    return neighbours >= e.frontier_min_cells;
  };
  // Breadth-first search from the robot over free cells with the planning clearance (cells near
  // the start may have less: the robot has to be able to leave where it stands). A first pass
  // keeps a comfortable distance from walls (paths through the middle); the second allows the
  // planning clearance itself.
  const auto start = grid_.index_of(pose_map.position());
  if (!start || start->ix < lo.ix || start->iy < lo.iy || start->ix > hi.ix || start->iy > hi.iy) {
    return result;
  }
  const int start_local = static_cast<int>(local(start->ix, start->iy));
  const Vec2 start_map = pose_map.position();
  int target = -1;
  // Dijkstra over free cells: step length times a penalty growing as the clearance falls under
  // 1 m, so that paths run down the middle of corridors rather than along a wall.
  // Frontier cells 8-connected to (ix, iy), counted up to `cap` (cluster size test).
  const auto cluster_at_least = [&](int ix, int iy, int cap) {
    m.cluster.clear();
    m.cluster.push_back(static_cast<int>(local(ix, iy)));
    for (std::size_t q = 0;
         q < m.cluster.size() && m.cluster.size() < static_cast<std::size_t>(cap); ++q) {
      const int cx = lo.ix + m.cluster[q] % w, cy = lo.iy + m.cluster[q] / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int jx = cx + dx, jy = cy + dy;
          if (jx < lo.ix || jy < lo.iy || jx > hi.ix || jy > hi.iy) continue;
          if (!grid_.is_frontier(GridIndex{jx, jy})) continue;
          const int jl = static_cast<int>(local(jx, jy));
          if (std::find(m.cluster.begin(), m.cluster.end(), jl) == m.cluster.end()) {
            m.cluster.push_back(jl);
          }
        }
      }
    }
    return m.cluster.size() >= static_cast<std::size_t>(cap);
  };
  const int help_cells = std::max(1, static_cast<int>(std::ceil(e.help_frontier_min_m / cell)));
  const auto search = [&](double min_clearance_m, bool use_blacklist, int min_cluster_cells) {
    m.parent.assign(n, -1);
    m.cost.assign(n, std::numeric_limits<float>::infinity());
    std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>, std::greater<>>
        open;
    m.queue.clear();
    m.parent[static_cast<std::size_t>(start_local)] = start_local;
    m.cost[static_cast<std::size_t>(start_local)] = 0.0F;
    open.emplace(0.0F, start_local);
    result.reachable_frontier_cells = 0;
    while (!open.empty()) {
      const auto [cost, cur] = open.top();
      open.pop();
      if (cost > m.cost[static_cast<std::size_t>(cur)]) continue;
      m.queue.push_back(cur);  // settled cells, in order
      const int cx = lo.ix + cur % w, cy = lo.iy + cur / w;
      const Vec2 c_map = grid_.centre_of(GridIndex{cx, cy});
      if ((c_map - start_map).norm() >= 1.0 && real_frontier(cx, cy) &&
          (min_cluster_cells <= 1 || cluster_at_least(cx, cy, min_cluster_cells))) {
        bool banned = false;
        if (use_blacklist) {
          for (const Vec2& b : m.blacklist) banned = banned || (b - c_map).norm() < 1.0;
        }
        if (!banned) {
          ++result.reachable_frontier_cells;
          target = cur;
          return;
        }
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = cx + dx, ny = cy + dy;
          if ((dx == 0 && dy == 0) || nx < lo.ix || ny < lo.iy || nx > hi.ix || ny > hi.iy) {
            continue;
          }
          const int nl = static_cast<int>(local(nx, ny));
          const GridIndex ni{nx, ny};
          if (grid_.at(ni) != CellState::kFree) continue;
          const double clear = static_cast<double>(m.clearance[static_cast<std::size_t>(nl)]);
          const bool near_start = (grid_.centre_of(ni) - start_map).norm() < min_clearance_m;
          if (!near_start && clear < min_clearance_m) continue;
          const double penalty = 1.0 + 4.0 * std::max(0.0, 1.0 - std::min(clear, 1.0));
          const float next =
              cost + static_cast<float>((dx != 0 && dy != 0 ? 1.4142 : 1.0) * penalty);
          if (next >= m.cost[static_cast<std::size_t>(nl)]) continue;
          m.cost[static_cast<std::size_t>(nl)] = next;
          m.parent[static_cast<std::size_t>(nl)] = cur;
          open.emplace(next, nl);
        }
      }
    }
  };
  search(m.clearance_m + 0.25, true, 1);
  if (target < 0) search(m.clearance_m, true, 1);
  result.real_frontier = target >= 0;
  bool needs_help = false;
  if (target < 0) {
    // Nothing the planner's clearance reaches: is a frontier worth a person's help left (a
    // cluster at least help_frontier_min_m long)? The nearest the robot's body reaches over
    // free cells first (through a gap narrower than the planner's clearance: the tunnel
    // entrance); the robot goes as near as it can and asks for help. Without one: done (Line 2).
    m.reached = m.queue;
    search(half_width + e.body_clearance_margin_m, false, help_cells);
    if (target < 0) {
      // None even so: P may show a passage narrower than it is (drift doubles walls), so any
      // frontier worth a person's help still counts, the nearest in a straight line. Only
      // leftovers too small for that remain: done.
      double best = std::numeric_limits<double>::infinity();
      for (int iy = lo.iy; iy <= hi.iy; ++iy) {
        for (int ix = lo.ix; ix <= hi.ix; ++ix) {
          const double d = (grid_.centre_of(GridIndex{ix, iy}) - start_map).norm();
          if (d >= best || !real_frontier(ix, iy) || !cluster_at_least(ix, iy, help_cells)) {
            continue;
          }
          best = d;
          target = static_cast<int>(local(ix, iy));
        }
      }
    }
    result.real_frontier = needs_help = target >= 0;
    result.reachable_frontier_cells = 0;
  }
  if (needs_help) {
    const Vec2 frontier = grid_.centre_of(GridIndex{lo.ix + target % w, lo.iy + target / w});
    target = -1;
    // Where the robot can stand with its front short of the stop distance from any obstacle.
    const double stand_m = 0.5 * m.config.robot.length_m + m.config.control.stop_distance_m;
    double best = std::numeric_limits<double>::infinity();
    for (const int cell_local : m.reached) {
      const Vec2 c = grid_.centre_of(GridIndex{lo.ix + cell_local % w, lo.iy + cell_local / w});
      if (static_cast<double>(m.clearance[static_cast<std::size_t>(cell_local)]) < stand_m)
        continue;
      const double d = (c - frontier).norm();
      if (d < best) best = d, target = cell_local;
    }
    if (target >= 0) {
      result.approach_found = true;
      result.frontier_map = frontier;
      result.approach_map = grid_.centre_of(GridIndex{lo.ix + target % w, lo.iy + target / w});
      // The path to the approach cell over the cells reached with the planning clearance.
      search(m.clearance_m, true, 1);  // reaches no frontier: settles every reachable cell
      target = -1;
      const GridIndex a = *grid_.index_of(result.approach_map);
      const int al = static_cast<int>(local(a.ix, a.iy));
      if (m.parent[static_cast<std::size_t>(al)] >= 0) target = al;
    }
  }
  if (target < 0) return result;
  result.found = !result.approach_found;
  result.target_map = grid_.centre_of(GridIndex{lo.ix + target % w, lo.iy + target / w});
  // Waypoints every ~0.5 m along the cell path, from the robot to the frontier.
  for (int cur = target; cur != start_local; cur = m.parent[static_cast<std::size_t>(cur)]) {
    travel_path_.push_back(grid_.centre_of(GridIndex{lo.ix + cur % w, lo.iy + cur / w}));
  }
  std::reverse(travel_path_.begin(), travel_path_.end());
  const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(0.5 / cell));
  std::size_t kept = 0;
  for (std::size_t i = 0; i < travel_path_.size(); ++i) {
    if ((i + 1) % stride == 0 || i + 1 == travel_path_.size())
      travel_path_[kept++] = travel_path_[i];
  }
  travel_path_.resize(kept);
  return result;
}

WheelCommand Explorer::control(const Pose2& pose_map, double time_s) {
  return control(pose_map, time_s, time_s);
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
  const ExplorerConfig& e = m.config.explorer;
  const RobotConfig& robot = m.config.robot;
  const ControlConfig& cc = m.config.control;
  ControlOutput& out = control_output_;
  out = ControlOutput{};
  const double dt = m.have_control ? std::clamp(time_s - m.last_control_s, 0.0, 0.5) : 0.0;
  if (m.have_pose && is_jump(m.last_pose, pose_map, time_s - m.last_time_s, robot, e)) {
    out.pose_jump = true;
    const Pose2 correction = pose_map.compose(m.last_pose.inverse());
    reanchor(correction, m.obstacles_map, travel_path_);
    grid_.new_epoch();
    if (m.controller.has_path()) {
      m.controller.set_path(transformed(m.controller.path(), correction),
                            m.controller.direction_sign(), m.controller.k_e());
    }
    m.hold = true;  // re-plan at the next planning step rather than track a stale phi
  }
  if (m.have_pose && output_.state == ExplorerState::kRecovering &&
      m.phase == Impl::RecoveryPhase::kTurn) {
    m.turned_rad += std::abs(wrap_angle(pose_map.yaw_rad - m.last_pose.yaw_rad));
  }
  m.have_control = true;
  m.last_control_s = time_s;
  m.have_pose = true;
  m.last_pose = pose_map;
  m.last_time_s = std::max(m.last_time_s, time_s);

  // Obstacles to respect: the last scan's points and the occupied cells of P within 2 m.
  m.nearby_map.assign(m.obstacles_map.begin(), m.obstacles_map.end());
  if (!grid_.empty()) {
    const int r = static_cast<int>(2.0 / grid_.cell_m());
    if (const auto c = grid_.index_of(pose_map.position())) {
      for (int iy = c->iy - r; iy <= c->iy + r; ++iy) {
        for (int ix = c->ix - r; ix <= c->ix + r; ++ix) {
          const GridIndex i{ix, iy};
          if (grid_.inside_bounds(i) && grid_.at(i) == CellState::kOccupied) {
            m.nearby_map.push_back(grid_.centre_of(i));
          }
        }
      }
    }
  }
  const double half_length = 0.5 * robot.length_m, half_width = robot.half_width_m();
  // The robot stands here: its footprint is free (a trail of known free cells as it drives),
  // shrunk by a cell so that pose drift does not mark free cells beyond a wall beside it.
  grid_.mark_footprint_free(pose_map, half_length - grid_.cell_m(), half_width - grid_.cell_m());
  // Never-seen cells the corners can sweep when turning in place or backing up.
  m.unknown_map.clear();
  if (e.unknown_blocks_sweep && !grid_.empty()) {
    const double reach = std::hypot(half_length, half_width) + e.turn_in_place_margin_m + 0.1;
    const int r = static_cast<int>(std::ceil(reach / grid_.cell_m()));
    if (const auto c = grid_.index_of(pose_map.position())) {
      for (int iy = c->iy - r; iy <= c->iy + r; ++iy) {
        for (int ix = c->ix - r; ix <= c->ix + r; ++ix) {
          const GridIndex i{ix, iy};
          // Never seen, or seen free before the last SLAM correction (P is not corrected: that
          // free cell may be where a wall is now).
          if (!grid_.inside_bounds(i) || grid_.at(i) == CellState::kOccupied) continue;
          if (grid_.at(i) == CellState::kFree && grid_.is_current(i)) continue;
          const Vec2 p = grid_.centre_of(i);
          // Under the footprint the robot stands: not an obstacle, whatever P says. Ahead of
          // the front the camera looks (and the planner decides).
          const Vec2 q = pose_map.to_child(p);
          if ((p - pose_map.position()).norm() <= reach && q.x() <= half_length &&
              footprint_distance(q, half_length, half_width) >= 0.0) {
            m.unknown_map.push_back(p);
          }
        }
      }
    }
  }
  out.obstacle_ahead_m = std::numeric_limits<double>::infinity();
  for (const Vec2& p : m.nearby_map) {
    const Vec2 q = pose_map.to_child(p);
    if (q.x() > 0.0 && std::abs(q.y()) <= half_width + cc.footprint_margin_m) {
      out.obstacle_ahead_m = std::min(out.obstacle_ahead_m, std::max(0.0, q.x() - half_length));
    }
  }

  WheelCommand cmd;
  switch (output_.state) {
    case ExplorerState::kExploring:
      if (!m.hold) cmd = m.controller.update({pose_map, dt, out.obstacle_ahead_m}).command;
      break;
    case ExplorerState::kTravelling: {
      if (m.hold) break;
      // Pure pursuit along the grid path: drop waypoints within tolerance, aim at the farthest
      // one within 1 m, tracked as the field of the line from here to it.
      const Vec2 p = pose_map.position();
      while (m.waypoint < travel_path_.size() &&
             (travel_path_[m.waypoint] - p).norm() < e.travel_waypoint_tolerance_m) {
        ++m.waypoint;
      }
      if ((p - m.progress_map).norm() > 0.3) {
        m.progress_map = p;
        m.progress_s = time_s;
      } else if (time_s - m.progress_s > 15.0 && !m.facing_target) {
        // No progress for a while (blocked, or the path runs too close to a wall): give up.
        m.blacklist.push_back(output_.target_map);
        travel_path_.clear();
        break;
      }
      if (m.waypoint >= travel_path_.size()) {
        if (m.approaching && !m.facing_target) {
          // At the approach cell: look at the frontier before asking for help (a turn the
          // safety check refuses for a second ends the look).
          const Vec2 d = m.approach_frontier_map - p;
          const double error = wrap_angle(std::atan2(d.y(), d.x()) - pose_map.yaw_rad);
          const bool refused =
              m.safety_stopped_since_s >= 0.0 && time_s - m.safety_stopped_since_s > 1.0;
          if (std::abs(error) > 0.3 && !refused) {
            cmd = {0.0, std::copysign(e.recovery_turn_rate_radps, error)};
          } else {
            m.facing_target = true;
          }
        }
        break;
      }
      if (!m.approaching && (output_.target_map - p).norm() < 2.0) {
        // Near enough to see the frontier: face it (the next planning step marks it seen; if it
        // is still a frontier then, it cannot be seen from here and is given up). Not nearer:
        // the camera sees the floor only from about 0.5 m ahead of it.
        const Vec2 d = output_.target_map - p;
        const double error = wrap_angle(std::atan2(d.y(), d.x()) - pose_map.yaw_rad);
        if (std::abs(error) > 0.3) {
          cmd = {0.0, std::copysign(e.recovery_turn_rate_radps, error)};
        } else {
          m.facing_target = true;
        }
        break;
      }
      std::size_t aim = m.waypoint;
      while (aim + 1 < travel_path_.size() && (travel_path_[aim + 1] - p).norm() <= 1.0) ++aim;
      m.controller.set_path(make_line(p, travel_path_[aim]), 1.0, cc.k_e_sharp);
      cmd = m.controller.update({pose_map, dt, out.obstacle_ahead_m}).command;
      break;
    }
    case ExplorerState::kRecovering:
      if (m.phase == Impl::RecoveryPhase::kTurn) {
        cmd = {0.0, m.turn_sign * e.recovery_turn_rate_radps};
        if (m.turned_rad >= e.recovery_turn_rad) {
          m.phase = m.backed_off ? Impl::RecoveryPhase::kFinished : Impl::RecoveryPhase::kBackoff;
          m.backoff_start = pose_map.position();
        }
      }
      if (m.phase == Impl::RecoveryPhase::kBackoff) {
        cmd = {-e.recovery_backoff_speed_mps, 0.0};
        if ((pose_map.position() - m.backoff_start).norm() >= e.recovery_backoff_m) {
          m.backed_off = true;  // turn (again) from here unless the look-around is complete
          m.phase = m.turned_rad >= e.recovery_turn_rad ? Impl::RecoveryPhase::kFinished
                                                        : Impl::RecoveryPhase::kTurn;
        }
      }
      if (m.phase == Impl::RecoveryPhase::kFinished) cmd = {};
      break;
    default:
      break;  // stuck, manual, done: stand still
  }
  cmd = saturate_skid_steer(cmd, robot, cc.track_width_m);

  // Safety: predict the footprint under the command; never get closer than the margin to a seen
  // obstacle (unless the command moves away from it).
  const auto min_clearance = [&](const WheelCommand& c, const std::vector<Vec2>& points) {
    double worst = std::numeric_limits<double>::infinity();
    constexpr int kSteps = 6;
    for (int k = 0; k <= kSteps; ++k) {
      const double t = cc.safety_horizon_s * k / kSteps;
      const double yaw = pose_map.yaw_rad + c.angular_radps * t;
      Pose2 p = pose_map;
      if (std::abs(c.angular_radps) < 1e-6) {
        p.x_m += c.linear_mps * t * std::cos(pose_map.yaw_rad);
        p.y_m += c.linear_mps * t * std::sin(pose_map.yaw_rad);
      } else {
        const double r = c.linear_mps / c.angular_radps;
        p.x_m += r * (std::sin(yaw) - std::sin(pose_map.yaw_rad));
        p.y_m -= r * (std::cos(yaw) - std::cos(pose_map.yaw_rad));
      }
      p.yaw_rad = yaw;
      // A point under the footprint now (a cell of P shifted there by pose drift, or the wall
      // the robot really touches) counts by its depth: a command may make it shallower, never
      // deeper (see safe() below).
      for (const Vec2& o : points) {
        worst = std::min(worst, footprint_distance(p.to_child(o), half_length, half_width));
      }
    }
    return worst;
  };
  if (cmd.linear_mps != 0.0 || cmd.angular_radps != 0.0) {
    const double now = min_clearance(WheelCommand{}, m.nearby_map);
    const double now_unknown =
        m.unknown_map.empty() ? 0.0 : min_clearance(WheelCommand{}, m.unknown_map);
    const auto safe = [&](const WheelCommand& c) {
      const double d = min_clearance(c, m.nearby_map);
      // Turning in place sweeps the corners beside the robot, mostly outside the camera's view:
      // keep more room for it.
      const bool turn_in_place = c.linear_mps == 0.0 && c.angular_radps != 0.0;
      const double margin = turn_in_place
                                ? std::max(cc.footprint_margin_m, e.turn_in_place_margin_m)
                                : cc.footprint_margin_m;
      if (!(d >= margin || d >= now - 1e-4)) return false;
      // Turning (the corner on the outside of the turn swings out) and backing up sweep ground
      // beside and behind the robot that the camera does not see now: a never-seen cell there
      // may be a wall (an inner corner passed beside the robot). Driving straight on does not.
      if (m.unknown_map.empty() || (c.linear_mps > 0.0 && c.angular_radps == 0.0)) return true;
      const double du = min_clearance(c, m.unknown_map);
      return du >= margin || du >= now_unknown - 1e-4;
    };
    if (!safe(cmd)) {
      out.safety_stop = true;
      if (output_.state == ExplorerState::kRecovering) {
        cmd = WheelCommand{};
      } else {
        // The nearest safe command: less turning first (a forward arc swings the rear corner on
        // the outside of the turn towards a wall beside the robot), then slower, then turning in
        // place; standing still when none is safe.
        const WheelCommand wanted = cmd;
        cmd = WheelCommand{};
        constexpr double kTurnScale[] = {0.5, 0.25, 0.0};
        constexpr double kSpeedScale[] = {1.0, 0.5};
        bool found = false;
        for (const double sv : kSpeedScale) {
          for (const double sw : kTurnScale) {
            const WheelCommand c{sv * wanted.linear_mps, sw * wanted.angular_radps};
            if (!found && c.linear_mps > 0.0 && safe(c)) cmd = c, found = true;
          }
        }
        const WheelCommand turn_only{0.0, wanted.angular_radps};
        if (!found && wanted.angular_radps != 0.0 && safe(turn_only)) cmd = turn_only;
      }
      if (output_.state == ExplorerState::kRecovering) {
        // Cannot turn here safely: back off first; cannot back off either: recovery is over.
        if (m.phase == Impl::RecoveryPhase::kTurn && !m.backed_off) {
          m.phase = Impl::RecoveryPhase::kBackoff;
          m.backoff_start = pose_map.position();
        } else {
          m.phase = Impl::RecoveryPhase::kFinished;
        }
      }
    }
  }
  // Stale information: slow down to a stop as the frame or the pose ages past its limit.
  out.frame_age_s = m.have_update ? time_s - m.last_update_s : 0.0;
  out.pose_age_s = time_s - pose_time_s;
  const double frame_limit_s = e.planning_period_s + e.frame_age_margin_s;
  out.freshness =
      std::min(m.have_update ? freshness(out.frame_age_s, e.planning_period_s, frame_limit_s) : 1.0,
               freshness(out.pose_age_s, 0.5 * e.max_pose_age_s, e.max_pose_age_s));
  cmd.linear_mps *= out.freshness;
  cmd.angular_radps *= out.freshness;
  if (!std::isfinite(cmd.linear_mps) || !std::isfinite(cmd.angular_radps)) cmd = WheelCommand{};
  if (output_.state == ExplorerState::kExploring && !m.hold && out.freshness >= 1.0) {
    // Standing still while exploring (held by the safety check or by an obstacle under the stop
    // distance): after a few seconds the next planning step starts a recovery. Ticks slowed by
    // stale information neither start nor end that wait (no recovery for a late frame).
    const bool stalled = std::abs(cmd.linear_mps) < 1e-3 && std::abs(cmd.angular_radps) < 0.05;
    if (!stalled) {
      m.blocked_since_s = -1.0;
    } else if (m.blocked_since_s < 0.0) {
      m.blocked_since_s = time_s;
    }
  }
  if (output_.state == ExplorerState::kTravelling) {
    if (out.safety_stop) {
      if (m.safety_stopped_since_s < 0.0) m.safety_stopped_since_s = time_s;
      if (time_s - m.safety_stopped_since_s > 10.0) {
        m.blacklist.push_back(output_.target_map);  // blocked on the way: try elsewhere
        travel_path_.clear();
      }
    } else {
      m.safety_stopped_since_s = -1.0;
    }
  }
  out.command = cmd;
  return cmd;
}

}  // namespace rb5
