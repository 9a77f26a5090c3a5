// The footprint safety filter (see footprint_safety.hpp for the rule).
#include "safety/footprint_safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb5 {

namespace {
constexpr int kHorizonSteps = 6;  // footprint poses checked along the horizon
// Never-seen cells are collected a little beyond what the corners can sweep (a cell's centre
// may lie that far from the part of it the footprint touches).
constexpr double kUnknownReachExtraM = 0.1;
// Clearances equal within this count as "not closer than now" (rounding along the horizon).
constexpr double kNotCloserTolM = 1e-4;
}  // namespace

double footprint_distance(const Vec2& q, double half_length, double half_width) {
  const double ex = std::abs(q.x()) - half_length, ey = std::abs(q.y()) - half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  return std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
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
  return p;
}

FootprintSafety::FootprintSafety(const FootprintSafetyParams& params) : params_(params) {
  scan_map_.reserve(4096);
  nearby_map_.reserve(8192);
  unknown_map_.reserve(1024);
}

void FootprintSafety::set_scan(const Scan& scan, const Pose2& pose_map) {
  scan_map_.clear();
  for (const ScanPoint& p : scan.points) scan_map_.push_back(pose_map.to_parent(p.point_base));
}

void FootprintSafety::reanchor(const Pose2& correction) {
  for (Vec2& p : scan_map_) p = correction.to_parent(p);
}

void FootprintSafety::gather(const Pose2& pose_map, const ExploredGrid& grid) {
  const double half_length = params_.half_length_m, half_width = params_.half_width_m;
  nearby_map_.assign(scan_map_.begin(), scan_map_.end());
  unknown_map_.clear();
  if (grid.empty()) return;
  const auto c = grid.index_of(pose_map.position());
  if (!c) return;
  const int r = static_cast<int>(params_.memory_radius_m / grid.cell_m());
  for (int iy = c->iy - r; iy <= c->iy + r; ++iy) {
    for (int ix = c->ix - r; ix <= c->ix + r; ++ix) {
      const GridIndex i{ix, iy};
      if (grid.inside_bounds(i) && grid.at(i) == CellState::kOccupied) {
        nearby_map_.push_back(grid.centre_of(i));
      }
    }
  }
  if (!params_.unknown_blocks_sweep) return;
  const double reach =
      std::hypot(half_length, half_width) + params_.turn_margin_m + kUnknownReachExtraM;
  const int ru = static_cast<int>(std::ceil(reach / grid.cell_m()));
  for (int iy = c->iy - ru; iy <= c->iy + ru; ++iy) {
    for (int ix = c->ix - ru; ix <= c->ix + ru; ++ix) {
      const GridIndex i{ix, iy};
      // Never seen, or seen free before the last SLAM correction (the grid is not corrected:
      // that free cell may be where a wall is now).
      if (!grid.inside_bounds(i) || grid.at(i) == CellState::kOccupied) continue;
      if (grid.at(i) == CellState::kFree && grid.is_current(i)) continue;
      const Vec2 p = grid.centre_of(i);
      // Under the footprint the robot stands: not an obstacle, whatever the grid says. Ahead of
      // the front the camera looks (and the planner decides).
      const Vec2 q = pose_map.to_child(p);
      if ((p - pose_map.position()).norm() <= reach && q.x() <= half_length &&
          footprint_distance(q, half_length, half_width) >= 0.0) {
        unknown_map_.push_back(p);
      }
    }
  }
}

double FootprintSafety::obstacle_ahead_m(const Pose2& pose_map, double side_margin_m) const {
  double ahead = std::numeric_limits<double>::infinity();
  for (const Vec2& p : nearby_map_) {
    const Vec2 q = pose_map.to_child(p);
    if (q.x() > 0.0 && std::abs(q.y()) <= params_.half_width_m + side_margin_m) {
      ahead = std::min(ahead, std::max(0.0, q.x() - params_.half_length_m));
    }
  }
  return ahead;
}

double FootprintSafety::min_clearance(const WheelCommand& c, const Pose2& pose_map,
                                      const std::vector<Vec2>& points) const {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= kHorizonSteps; ++k) {
    const double t = params_.horizon_s * k / kHorizonSteps;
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
    for (const Vec2& o : points) {
      worst = std::min(
          worst, footprint_distance(p.to_child(o), params_.half_length_m, params_.half_width_m));
    }
  }
  return worst;
}

double FootprintSafety::clearance_m(const WheelCommand& command, const Pose2& pose_map) const {
  return min_clearance(command, pose_map, nearby_map_);
}

bool FootprintSafety::safe(const WheelCommand& c, const Pose2& pose_map, double now,
                           double now_unknown, double& d) const {
  d = min_clearance(c, pose_map, nearby_map_);
  // Turning in place sweeps the corners beside the robot, mostly outside the camera's view:
  // keep more room for it.
  const bool turn_in_place = c.linear_mps == 0.0 && c.angular_radps != 0.0;
  const double margin = turn_in_place ? params_.turn_margin_m : params_.margin_m;
  if (!(d >= margin || d >= now - kNotCloserTolM)) return false;
  // Turning (the corner on the outside of the turn swings out) and backing up sweep ground
  // beside and behind the robot that the camera does not see now: a never-seen cell there may
  // be a wall (an inner corner passed beside the robot). Driving straight on does not.
  if (unknown_map_.empty() || (c.linear_mps > 0.0 && c.angular_radps == 0.0)) return true;
  const double du = min_clearance(c, pose_map, unknown_map_);
  return du >= margin || du >= now_unknown - kNotCloserTolM;
}

bool FootprintSafety::is_safe(const WheelCommand& command, const Pose2& pose_map) const {
  if (command.linear_mps == 0.0 && command.angular_radps == 0.0) return true;
  const double now = min_clearance(WheelCommand{}, pose_map, nearby_map_);
  const double now_unknown =
      unknown_map_.empty() ? 0.0 : min_clearance(WheelCommand{}, pose_map, unknown_map_);
  double d = 0.0;
  return safe(command, pose_map, now, now_unknown, d);
}

SafetyVerdict FootprintSafety::filter(const WheelCommand& wanted, const Pose2& pose_map,
                                      bool substitute) const {
  SafetyVerdict v{wanted, false, std::numeric_limits<double>::infinity()};
  if (wanted.linear_mps == 0.0 && wanted.angular_radps == 0.0) return v;  // standing is safe
  const double now = min_clearance(WheelCommand{}, pose_map, nearby_map_);
  const double now_unknown =
      unknown_map_.empty() ? 0.0 : min_clearance(WheelCommand{}, pose_map, unknown_map_);
  if (safe(wanted, pose_map, now, now_unknown, v.clearance_m)) return v;
  v.stopped = true;
  v.command = WheelCommand{};
  v.clearance_m = now;
  if (!substitute) return v;
  // Less turning first (a forward arc swings the rear corner on the outside of the turn towards
  // a wall beside the robot), then slower, then turning in place.
  constexpr double kTurnScale[] = {0.5, 0.25, 0.0};
  constexpr double kSpeedScale[] = {1.0, 0.5};
  for (const double sv : kSpeedScale) {
    for (const double sw : kTurnScale) {
      const WheelCommand c{sv * wanted.linear_mps, sw * wanted.angular_radps};
      double d = 0.0;
      if (c.linear_mps > 0.0 && safe(c, pose_map, now, now_unknown, d)) {
        v.command = c;
        v.clearance_m = d;
        return v;
      }
    }
  }
  const WheelCommand turn_only{0.0, wanted.angular_radps};
  double d = 0.0;
  if (wanted.angular_radps != 0.0 && safe(turn_only, pose_map, now, now_unknown, d)) {
    v.command = turn_only;
    v.clearance_m = d;
  }
  return v;
}

}  // namespace rb5
