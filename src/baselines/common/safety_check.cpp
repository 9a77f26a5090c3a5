#include "baselines/common/safety_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb5::baselines {

namespace {
constexpr double kMemoryRadiusM = 2.0;  // occupied grid cells this near count (as in rb5)
constexpr int kHorizonSteps = 6;        // footprint poses checked along the horizon
}  // namespace

double footprint_distance(const Vec2& q, double half_length, double half_width) {
  const double ex = std::abs(q.x()) - half_length, ey = std::abs(q.y()) - half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  return std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
}

SafetyCheck::SafetyCheck(const Config& config)
    : robot_(config.robot),
      margin_m_(config.control.footprint_margin_m),
      turn_margin_m_(
          std::max(config.control.footprint_margin_m, config.explorer.turn_in_place_margin_m)),
      horizon_s_(config.control.safety_horizon_s),
      unknown_blocks_sweep_(config.explorer.unknown_blocks_sweep) {
  scan_map_.reserve(4096);
  nearby_map_.reserve(4096);
  unknown_map_.reserve(1024);
}

void SafetyCheck::set_scan(const Scan& scan, const Pose2& pose_map) {
  scan_map_.clear();
  for (const ScanPoint& p : scan.points) scan_map_.push_back(pose_map.to_parent(p.point_base));
}

void SafetyCheck::reanchor(const Pose2& correction) {
  for (Vec2& p : scan_map_) p = correction.to_parent(p);
}

double SafetyCheck::min_clearance(const WheelCommand& c, const Pose2& pose_map,
                                  const std::vector<Vec2>& points) const {
  const double half_length = 0.5 * robot_.length_m, half_width = robot_.half_width_m();
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= kHorizonSteps; ++k) {
    const double t = horizon_s_ * k / kHorizonSteps;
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
      worst = std::min(worst, footprint_distance(p.to_child(o), half_length, half_width));
    }
  }
  return worst;
}

bool SafetyCheck::safe(const WheelCommand& c, const Pose2& pose_map, double now,
                       double now_unknown) const {
  const double d = min_clearance(c, pose_map, nearby_map_);
  const bool turn_in_place = c.linear_mps == 0.0 && c.angular_radps != 0.0;
  const double margin = turn_in_place ? turn_margin_m_ : margin_m_;
  if (!(d >= margin || d >= now - 1e-4)) return false;
  // Turns and backing up sweep unseen ground beside and behind the robot; straight on does not.
  if (unknown_map_.empty() || (c.linear_mps > 0.0 && c.angular_radps == 0.0)) return true;
  const double du = min_clearance(c, pose_map, unknown_map_);
  return du >= margin || du >= now_unknown - 1e-4;
}

SafetyResult SafetyCheck::filter(const WheelCommand& wanted, const Pose2& pose_map,
                                 const ExploredGrid& grid) {
  SafetyResult result{wanted, false};
  if (wanted.linear_mps == 0.0 && wanted.angular_radps == 0.0) return result;
  const double half_length = 0.5 * robot_.length_m, half_width = robot_.half_width_m();
  nearby_map_.assign(scan_map_.begin(), scan_map_.end());
  unknown_map_.clear();
  if (!grid.empty()) {
    if (const auto c = grid.index_of(pose_map.position())) {
      const int r = static_cast<int>(kMemoryRadiusM / grid.cell_m());
      for (int iy = c->iy - r; iy <= c->iy + r; ++iy) {
        for (int ix = c->ix - r; ix <= c->ix + r; ++ix) {
          const GridIndex i{ix, iy};
          if (grid.inside_bounds(i) && grid.at(i) == CellState::kOccupied) {
            nearby_map_.push_back(grid.centre_of(i));
          }
        }
      }
      if (unknown_blocks_sweep_) {
        const double reach = std::hypot(half_length, half_width) + turn_margin_m_ + 0.1;
        const int ru = static_cast<int>(std::ceil(reach / grid.cell_m()));
        for (int iy = c->iy - ru; iy <= c->iy + ru; ++iy) {
          for (int ix = c->ix - ru; ix <= c->ix + ru; ++ix) {
            const GridIndex i{ix, iy};
            if (!grid.inside_bounds(i) || grid.at(i) == CellState::kOccupied) continue;
            if (grid.at(i) == CellState::kFree && grid.is_current(i)) continue;
            const Vec2 p = grid.centre_of(i);
            const Vec2 q = pose_map.to_child(p);
            if ((p - pose_map.position()).norm() <= reach && q.x() <= half_length &&
                footprint_distance(q, half_length, half_width) >= 0.0) {
              unknown_map_.push_back(p);
            }
          }
        }
      }
    }
  }
  const double now = min_clearance(WheelCommand{}, pose_map, nearby_map_);
  const double now_unknown =
      unknown_map_.empty() ? 0.0 : min_clearance(WheelCommand{}, pose_map, unknown_map_);
  if (safe(wanted, pose_map, now, now_unknown)) return result;
  result.stopped = true;
  result.command = WheelCommand{};
  constexpr double kTurnScale[] = {0.5, 0.25, 0.0};
  constexpr double kSpeedScale[] = {1.0, 0.5};
  for (const double sv : kSpeedScale) {
    for (const double sw : kTurnScale) {
      const WheelCommand c{sv * wanted.linear_mps, sw * wanted.angular_radps};
      if (c.linear_mps > 0.0 && safe(c, pose_map, now, now_unknown)) {
        result.command = c;
        return result;
      }
    }
  }
  const WheelCommand turn_only{0.0, wanted.angular_radps};
  if (wanted.angular_radps != 0.0 && safe(turn_only, pose_map, now, now_unknown)) {
    result.command = turn_only;
  }
  return result;
}

}  // namespace rb5::baselines
