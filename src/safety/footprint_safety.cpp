// The footprint safety filter (see footprint_safety.hpp for the rule).
#include "safety/footprint_safety.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rb5 {

namespace {
// Never-seen cells are collected a little beyond what the corners can sweep (a cell's centre
// may lie that far from the part of it the footprint touches).
constexpr double kUnknownReachExtraM = 0.1;
// Clearances equal within this count as "not closer than now" (rounding along the horizon).
constexpr double kNotCloserTolM = 1e-4;
// A new scan is kept beside the previous one when the robot moved or turned this much since it;
// otherwise it replaces it (24 kept scans cover about 2.4 m of driving).
constexpr double kKeptScanSpacingM = 0.1;
constexpr double kKeptScanTurnRad = 0.2;
// The trail of footprints: one pose kept per this much driving or turning; a trail footprint
// counts this much smaller (the odometry's drift over the trail's few metres).
constexpr double kTrailSpacingM = 0.05;
constexpr double kTrailTurnRad = 0.1;
constexpr double kTrailShrinkM = 0.03;
// Room for a refused turn is looked for this finely along the robot's heading.
constexpr double kRoomStepM = 0.1;
// A kept point outside the grid (index_of's nullopt; the grid's indices are never negative).
constexpr GridIndex kNoCell{-1, -1};
}  // namespace

double footprint_distance(const Vec2& q, double half_length, double half_width) {
  const double ex = std::abs(q.x()) - half_length, ey = std::abs(q.y()) - half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  // hypot(x, 0) is |x| exactly (C Annex F): only beyond a corner is hypot needed.
  if (ex <= 0.0) return ey;
  if (ey <= 0.0) return ex;
  return std::hypot(ex, ey);
}

FootprintSafetyParams footprint_safety_params(const RobotConfig& robot,
                                              const ControlConfig& control,
                                              const ExplorerConfig& explorer) {
  FootprintSafetyParams p;
  p.half_length_m = 0.5 * robot.length_m;
  p.half_width_m = robot.half_width_m();
  p.margin_m = control.footprint_margin_m;
  p.turn_margin_m = std::max(control.footprint_margin_m, explorer.turn_in_place_margin_m);
  p.horizon_s = control.safety_horizon_s;
  p.unknown_blocks_sweep = explorer.unknown_blocks_sweep;
  p.memory_radius_m = explorer.safety_memory_radius_m;
  p.memory_inflation_cells = explorer.safety_memory_inflation_cells;
  p.scan_memory_m = explorer.safety_scan_memory_m;
  p.room_max_m = explorer.safety_room_max_m;
  p.room_speed_mps = explorer.safety_room_speed_mps;
  p.arc_radius_m = explorer.safety_arc_radius_m;
  return p;
}

FootprintSafety::FootprintSafety(const FootprintSafetyParams& params) : params_(params) {
  scan_map_.reserve(4096);
  nearby_map_.reserve(8192);
  unknown_map_.reserve(1024);
  for (KeptScan& k : kept_) {
    k.points_map.reserve(2048);
    k.cells.reserve(2048);
  }
}

void FootprintSafety::set_scan(const Scan& scan, const Pose2& pose_map) {
  scan_map_.clear();
  for (const ScanPoint& p : scan.points) scan_map_.push_back(pose_map.to_parent(p.point_base));
  // Kept beside the newest scan when the robot moved or turned since it, else in its place.
  const KeptScan& newest = kept_[newest_kept_];
  if (newest.used &&
      ((pose_map.position() - newest.pose_map.position()).norm() >= kKeptScanSpacingM ||
       std::abs(wrap_angle(pose_map.yaw_rad - newest.pose_map.yaw_rad)) >= kKeptScanTurnRad)) {
    newest_kept_ = (newest_kept_ + 1) % kKeptScans;
  }
  KeptScan& k = kept_[newest_kept_];
  k.pose_map = pose_map;
  k.points_map.assign(scan_map_.begin(), scan_map_.end());
  k.cells_valid = false;
  k.used = true;
}

void FootprintSafety::reanchor(const Pose2& correction) {
  for (Vec2& p : scan_map_) p = correction.to_parent(p);
  for (KeptScan& k : kept_) {
    k.pose_map = correction.compose(k.pose_map);
    for (Vec2& p : k.points_map) p = correction.to_parent(p);
    k.cells_valid = false;
  }
  for (std::size_t i = 0; i < trail_size_; ++i) trail_[i] = correction.compose(trail_[i]);
}

void FootprintSafety::gather(const Pose2& pose_map, const ExploredGrid& grid) {
  const Pose2& last = trail_[(trail_next_ + kTrailPoses - 1) % kTrailPoses];
  if (trail_size_ == 0 || (pose_map.position() - last.position()).norm() >= kTrailSpacingM ||
      std::abs(wrap_angle(pose_map.yaw_rad - last.yaw_rad)) >= kTrailTurnRad) {
    trail_[trail_next_] = pose_map;
    trail_next_ = (trail_next_ + 1) % kTrailPoses;
    trail_size_ = std::min(trail_size_ + 1, kTrailPoses);
  }
  // The trail's cos and sin once here, not once per cell and trail pose (on_trail, trail_m).
  for (std::size_t i = 0; i < trail_size_; ++i) trail_frames_[i] = ChildFrame(trail_[i]);
  nearby_map_.assign(scan_map_.begin(), scan_map_.end());
  memory_from_ = nearby_map_.size();
  unknown_map_.clear();
  if (grid.empty()) return;
  memory_inflation_m_ = params_.memory_inflation_cells * grid.cell_m();
  // A cell's own square reaches its centre's half diagonal from it (whatever the heading), or
  // the inflation when that is smaller (a cell counted nearer its centre).
  memory_square_m_ = std::min(memory_inflation_m_, std::sqrt(0.5) * grid.cell_m());
  const auto c = grid.index_of(pose_map.position());
  if (!c) return;
  gather_memory(pose_map, grid, *c, static_cast<int>(params_.memory_radius_m / grid.cell_m()));
  if (params_.unknown_blocks_sweep) gather_unknown(pose_map, grid, *c);
}

// The occupied cells of P around the robot. A cell holding a point of a recent scan counts by
// that point (the one nearest the footprint), exactly, before the kept-cell rule: the point is
// where the camera saw the wall, the cell only where it may be (a tunnel's 0.9 m entrance is
// passable by its posts' points, not by their cells counted a cell nearer). Other occupied
// cells count by their centre, `memory_inflation_cells` nearer (after memory_from_).
void FootprintSafety::gather_memory(const Pose2& pose_map, const ExploredGrid& grid,
                                    const GridIndex& c, int r) {
  const int side = 2 * r + 1;
  const ChildFrame to_robot(pose_map);
  const std::size_t window = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  window_point_.assign(window, 0u);
  window_distance_m_.resize(window);
  const GridGeometry geometry{grid.origin_map(), grid.cell_m(), grid.width(), grid.height()};
  const auto distance = [&](const Vec2& p) {
    return footprint_distance(to_robot(p), params_.half_length_m, params_.half_width_m);
  };
  for (KeptScan& k : kept_) {
    if (!k.used || (k.pose_map.position() - pose_map.position()).norm() > params_.scan_memory_m) {
      continue;
    }
    // The points' cells change only with the points (a new scan, a SLAM correction) or the
    // grid's geometry, not every tick: index_of per point per tick was 3 % of a run.
    if (!k.cells_valid || !(k.cells_for == geometry)) {
      k.cells.clear();
      for (const Vec2& p : k.points_map) k.cells.push_back(grid.index_of(p).value_or(kNoCell));
      k.cells_for = geometry;
      k.cells_valid = true;
    }
    for (std::size_t n = 0; n < k.points_map.size(); ++n) {
      const GridIndex& i = k.cells[n];
      if (i == kNoCell || std::abs(i.ix - c.ix) > r || std::abs(i.iy - c.iy) > r ||
          grid.at(i) != CellState::kOccupied) {
        continue;
      }
      const Vec2& p = k.points_map[n];
      const std::size_t w = static_cast<std::size_t>(i.iy - c.iy + r) * side +
                            static_cast<std::size_t>(i.ix - c.ix + r);
      std::uint32_t& slot = window_point_[w];
      double& slot_d = window_distance_m_[w];
      if (slot == 0u) {
        nearby_map_.push_back(p);
        slot = static_cast<std::uint32_t>(nearby_map_.size());
        slot_d = std::numeric_limits<double>::quiet_NaN();  // computed when a rival comes
        continue;
      }
      // The point nearest the footprint stands for the cell (the first of equals); each
      // distance is computed once, and only for a cell that holds several points.
      if (std::isnan(slot_d)) slot_d = distance(nearby_map_[slot - 1u]);
      const double d = distance(p);
      if (d < slot_d) {
        nearby_map_[slot - 1u] = p;
        slot_d = d;
      }
    }
  }
  memory_from_ = nearby_map_.size();
  for (int iy = c.iy - r; iy <= c.iy + r; ++iy) {
    for (int ix = c.ix - r; ix <= c.ix + r; ++ix) {
      const GridIndex i{ix, iy};
      const std::size_t w =
          static_cast<std::size_t>(iy - c.iy + r) * side + static_cast<std::size_t>(ix - c.ix + r);
      if (window_point_[w] == 0u && grid.inside_bounds(i) && grid.at(i) == CellState::kOccupied) {
        nearby_map_.push_back(grid.centre_of(i));
      }
    }
  }
}

double FootprintSafety::trail_m(const Vec2& p_map) const {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < trail_size_; ++i) {
    nearest = std::min(nearest, footprint_distance(trail_frames_[i](p_map), params_.half_length_m,
                                                   params_.half_width_m));
  }
  return nearest;
}

bool FootprintSafety::on_trail(const Vec2& p_map) const {
  for (std::size_t i = 0; i < trail_size_; ++i) {
    if (footprint_distance(trail_frames_[i](p_map), params_.half_length_m - kTrailShrinkM,
                           params_.half_width_m - kTrailShrinkM) < 0.0) {
      return true;
    }
  }
  return false;
}

// The cells a turn or back-off must not sweep: never seen, or seen free before the last SLAM
// correction, except under the footprint now or on the trail of footprints the robot stood on
// lately (it came from there: after a correction its own trail is not a wall).
void FootprintSafety::gather_unknown(const Pose2& pose_map, const ExploredGrid& grid,
                                     const GridIndex& c) {
  const double half_length = params_.half_length_m, half_width = params_.half_width_m;
  // The corners' sweep from here, or from as far on or back as the room for a turn is sought.
  const double reach = std::hypot(half_length, half_width) + params_.turn_margin_m +
                       kUnknownReachExtraM + params_.room_max_m;
  const int ru = static_cast<int>(std::ceil(reach / grid.cell_m()));
  const ChildFrame to_robot(pose_map);
  for (int iy = c.iy - ru; iy <= c.iy + ru; ++iy) {
    for (int ix = c.ix - ru; ix <= c.ix + ru; ++ix) {
      const GridIndex i{ix, iy};
      // Never seen, or seen free before the last SLAM correction (the grid is not corrected:
      // that free cell may be where a wall is now).
      if (!grid.inside_bounds(i) || grid.at(i) == CellState::kOccupied) continue;
      if (grid.at(i) == CellState::kFree && grid.is_current(i)) continue;
      const Vec2 p = grid.centre_of(i);
      // Under the footprint the robot stands: not an obstacle, whatever the grid says. Ahead of
      // the front the camera looks (and the planner decides).
      const Vec2 q = to_robot(p);
      if ((p - pose_map.position()).norm() <= reach && q.x() <= half_length &&
          footprint_distance(q, half_length, half_width) >= 0.0 && !on_trail(p)) {
        unknown_map_.push_back(p);
      }
    }
  }
}

double FootprintSafety::obstacle_ahead_m(const Pose2& pose_map, double side_margin_m) const {
  double ahead = std::numeric_limits<double>::infinity();
  const ChildFrame to_robot(pose_map);
  for (const Vec2& p : nearby_map_) {
    const Vec2 q = to_robot(p);
    if (q.x() > 0.0 && std::abs(q.y()) <= params_.half_width_m + side_margin_m) {
      ahead = std::min(ahead, std::max(0.0, q.x() - params_.half_length_m));
    }
  }
  return ahead;
}

// The footprint poses along the horizon under `c` (k = 0 is the pose now).
void FootprintSafety::predict(const WheelCommand& c, const Pose2& pose_map,
                              std::array<Pose2, kHorizonPoses>& poses) const {
  for (int k = 0; k < kHorizonPoses; ++k) {
    const double t = params_.horizon_s * k / (kHorizonPoses - 1);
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
    poses[static_cast<std::size_t>(k)] = p;
  }
}

FootprintSafety::Sweep FootprintSafety::sweep(const WheelCommand& c, const Pose2& pose_map,
                                              const std::vector<Vec2>& points,
                                              std::size_t inflated_from, double inflation_m,
                                              double square_m) const {
  std::array<Pose2, kHorizonPoses> poses;
  predict(c, pose_map, poses);
  std::array<ChildFrame, kHorizonPoses> frames;
  for (std::size_t k = 0; k < poses.size(); ++k) frames[k] = ChildFrame(poses[k]);
  Sweep s;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool cell = i >= inflated_from;
    const double shift = cell ? inflation_m : 0.0;
    // Nearer than this (by its centre) the obstacle itself reaches the footprint: a point at
    // once, a remembered cell when its square does.
    const double solid = cell ? square_m : 0.0;
    double now = 0.0;
    Vec2 q_now = Vec2::Zero();
    double nearest = std::numeric_limits<double>::infinity();  // min over the poses so far
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Vec2 q = frames[k](points[i]);
      if (k == 0) q_now = q;
      // Beyond a corner and clearly (a relative 1e-9, far above hypot's ulp) farther than the
      // nearest pose so far, the distance cannot lower the minimum: its hypot is skipped (not
      // for a minimum whose square could underflow).
      const double ex = std::abs(q.x()) - params_.half_length_m;
      const double ey = std::abs(q.y()) - params_.half_width_m;
      if (ex > 0.0 && ey > 0.0 && nearest > 1e-100 &&
          ex * ex + ey * ey > nearest * nearest * (1.0 + 1e-9)) {
        continue;
      }
      nearest =
          std::min(nearest, footprint_distance(q, params_.half_length_m, params_.half_width_m));
      if (k == 0) now = nearest;
    }
    // Rounding is monotonic: min over k of (d_k - shift) is (min over k of d_k) - shift.
    const double worst = nearest - shift;
    s.min_m = std::min(s.min_m, worst);
    // No command brings an obstacle (a cell: its square) under the footprint, or one under it
    // now (pose drift) deeper: whatever the floor below, that is a contact the filter plans. A
    // remembered cell may reach as deep as it did under a footprint the robot stood on lately
    // (the trail: its square is not all wall; backing out of a drifted corridor).
    if (nearest < solid - kNotCloserTolM && nearest < now - kNotCloserTolM &&
        (!cell || nearest < trail_m(points[i]) - kNotCloserTolM)) {
      s.deeper = true;
    }
    // Under the footprint now by its own position (drift): it sets no floor for the others.
    if (now < 0.0) continue;
    // The floor ("no closer than now") is kept per side of the robot: a wall on one side sets
    // none for the other; along one side, the points ahead may come as near as the nearest of
    // them is now (driving parallel) and a turn away may swing the rear corner as near.
    const std::size_t side = q_now.y() >= 0.0 ? 0u : 1u;
    s.now_m[side] = std::min(s.now_m[side], now - shift);
    s.worst_m[side] = std::min(s.worst_m[side], worst);
  }
  return s;
}

double FootprintSafety::obstacle_clearance(const WheelCommand& c, const Pose2& pose_map) const {
  return sweep(c, pose_map, nearby_map_, memory_from_, memory_inflation_m_, memory_square_m_).min_m;
}

double FootprintSafety::clearance_m(const WheelCommand& command, const Pose2& pose_map) const {
  return obstacle_clearance(command, pose_map);
}

// A sweep passes when, on each side, the points outside the footprint keep the margin or get
// no closer than the nearest of them is now, and no point under the footprint gets deeper.
bool FootprintSafety::passes(const Sweep& s, double margin_m) {
  if (s.deeper) return false;
  for (std::size_t q = 0; q < s.now_m.size(); ++q) {
    if (s.worst_m[q] < margin_m && s.worst_m[q] < s.now_m[q] - kNotCloserTolM) return false;
  }
  return true;
}

bool FootprintSafety::safe(const WheelCommand& c, const Pose2& pose_map, double& d,
                           bool as_turn) const {
  const Sweep obstacles =
      sweep(c, pose_map, nearby_map_, memory_from_, memory_inflation_m_, memory_square_m_);
  d = obstacles.min_m;
  // Turning in place (or a turning arc standing in for it) sweeps the corners beside the robot,
  // mostly outside the camera's view: keep more room for it.
  const bool turn_in_place = as_turn || (c.linear_mps == 0.0 && c.angular_radps != 0.0);
  const double margin = turn_in_place ? params_.turn_margin_m : params_.margin_m;
  if (!passes(obstacles, margin)) return false;
  // Turning (the corner on the outside of the turn swings out) and backing up sweep ground
  // beside and behind the robot that the camera does not see now: a never-seen cell there may
  // be a wall (an inner corner passed beside the robot). Driving straight on does not.
  if (unknown_map_.empty() || (c.linear_mps > 0.0 && c.angular_radps == 0.0)) return true;
  return passes(sweep(c, pose_map, unknown_map_), margin);
}

bool FootprintSafety::is_safe(const WheelCommand& command, const Pose2& pose_map) const {
  if (command.linear_mps == 0.0 && command.angular_radps == 0.0) return true;
  double d = 0.0;
  return safe(command, pose_map, d);
}

SafetyVerdict FootprintSafety::filter(const WheelCommand& wanted, const Pose2& pose_map,
                                      bool substitute) const {
  SafetyVerdict v{wanted, false, std::numeric_limits<double>::infinity()};
  if (wanted.linear_mps == 0.0 && wanted.angular_radps == 0.0) return v;  // standing is safe
  if (safe(wanted, pose_map, v.clearance_m)) return v;
  v.stopped = true;
  v.command = WheelCommand{};
  v.clearance_m = obstacle_clearance(WheelCommand{}, pose_map);
  if (!substitute) return v;
  // Less turning first (a forward arc swings the rear corner on the outside of the turn towards
  // a wall beside the robot), then slower, then turning in place.
  constexpr double kTurnScale[] = {0.5, 0.25, 0.0};
  constexpr double kSpeedScale[] = {1.0, 0.5};
  for (const double sv : kSpeedScale) {
    for (const double sw : kTurnScale) {
      const WheelCommand c{sv * wanted.linear_mps, sw * wanted.angular_radps};
      double d = 0.0;
      if (c.linear_mps > 0.0 && safe(c, pose_map, d)) {
        v.command = c;
        v.clearance_m = d;
        return v;
      }
    }
  }
  const WheelCommand turn_only{0.0, wanted.angular_radps};
  double d = 0.0;
  if (wanted.angular_radps != 0.0 && safe(turn_only, pose_map, d)) {
    v.command = turn_only;
    v.clearance_m = d;
    return v;
  }
  if (wanted.angular_radps == 0.0) return v;
  if (turning_arc(wanted.angular_radps, pose_map, v)) return v;
  room_to_turn(wanted.angular_radps, pose_map, v);
  return v;
}

// A turn refused in place may pass as an arc about a point `arc_radius_m` to one side: moving
// while turning, the front corner that swings towards a wall ahead (or the rear one towards a wall
// behind) advances at (turn rate x half width) less (or more) the speed; about a point near the
// side a corner's swing towards the wall cancels. Forward first (the camera sees ahead), then
// backward: asked again every tick, the two alternate as each runs out of room, a multi-point turn
// that keeps turning the wanted way. The full turn rate first, then half. Each keeps the
// turn-in-place margin and the never-seen cells' rule: it sweeps the same unseen ground. A corner
// beside a wall swings out at (turn rate x half length) whatever the speed: no arc helps there.
bool FootprintSafety::turning_arc(double turn_radps, const Pose2& pose_map,
                                  SafetyVerdict& v) const {
  if (params_.arc_radius_m <= 0.0) return false;
  constexpr double kArcTurnScale[] = {1.0, 0.5};
  for (const double sw : kArcTurnScale) {
    const double w = sw * turn_radps;
    for (const double sign : {1.0, -1.0}) {
      const WheelCommand c{sign * params_.arc_radius_m * std::abs(w), w};
      double d = 0.0;
      if (!safe(c, pose_map, d, true)) continue;
      v.command = c;
      v.clearance_m = d;
      v.arc = true;
      return true;
    }
  }
  return false;
}

// A turn refused here (a corner would swing into a wall beside or behind the robot) may pass a
// little further on or back: drive straight there, the nearest first, on before back (the camera
// sees ahead). Both the straight move (its whole length, as one sweep) and the turn from its end
// must be safe. Asked again every tick, the move ends where the turn passes.
bool FootprintSafety::room_to_turn(double turn_radps, const Pose2& pose_map,
                                   SafetyVerdict& v) const {
  if (params_.room_max_m <= 0.0 || params_.horizon_s <= 0.0) return false;
  const WheelCommand turn{0.0, turn_radps};
  const int steps = static_cast<int>(std::floor(params_.room_max_m / kRoomStepM + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    const double dist = k * kRoomStepM;
    for (const double sign : {1.0, -1.0}) {
      const WheelCommand move{sign * dist / params_.horizon_s, 0.0};
      double clear = 0.0, unused = 0.0;
      if (!safe(move, pose_map, clear)) continue;
      Pose2 there = pose_map;
      there.x_m += sign * dist * std::cos(pose_map.yaw_rad);
      there.y_m += sign * dist * std::sin(pose_map.yaw_rad);
      if (!safe(turn, there, unused)) continue;
      v.command = WheelCommand{sign * params_.room_speed_mps, 0.0};
      v.clearance_m = clear;
      v.making_room = true;
      return true;
    }
  }
  return false;
}

}  // namespace rb5
