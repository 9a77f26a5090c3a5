// Candidates (Algorithm 1 Line 5, Eq. 9) and the cost of Eq. 10 (Line 8).
#include "planning/candidate_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "path/path_factory.hpp"

namespace rb5 {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("planning.") + field + " = " + std::to_string(value) +
                                " is invalid: " + rule);
  }
}
bool in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

double cubic_y(const CubicPath& k, double x) {
  return ((k.a * x + k.b) * x + k.c) * x + k.d;
}

}  // namespace

const char* to_string(Infeasibility why) {
  switch (why) {
    case Infeasibility::kNone:
      return "feasible";
    case Infeasibility::kTooShort:
      return "too short";
    case Infeasibility::kBehind:
      return "behind";
    case Infeasibility::kTooCurved:
      return "too curved";
    case Infeasibility::kObstacle:
      return "obstacle";
    case Infeasibility::kOutsideView:
      return "outside view";
    case Infeasibility::kUnobserved:
      return "unobserved";
  }
  return "?";
}

void validate(const PlanningConfig& c) {
  require(in(c.safety_margin_m, 0.0, 5.0), "safety_margin_m", c.safety_margin_m,
          "must be in [0, 5]");
  require(c.candidate_count >= 3 && c.candidate_count <= 1001, "candidate_count",
          static_cast<double>(c.candidate_count), "must be in [3, 1001]");
  require(in(c.min_end_range_m, 0.0, 100.0), "min_end_range_m", c.min_end_range_m,
          "must be in [0, 100]");
  require(in(c.max_end_range_m, c.min_end_range_m, 100.0), "max_end_range_m", c.max_end_range_m,
          "must be in [min_end_range_m, 100]");
  require(c.end_range_attempts >= 1 && c.end_range_attempts <= 20, "end_range_attempts",
          static_cast<double>(c.end_range_attempts), "must be in [1, 20]");
  require(in(c.end_range_step_m, 0.05, 10.0), "end_range_step_m", c.end_range_step_m,
          "must be in [0.05, 10]");
  require(in(c.end_slope_ratio, -2.0, 2.0), "end_slope_ratio", c.end_slope_ratio,
          "must be in [-2, 2]");
  require(in(c.sample_step_m, 0.005, 1.0), "sample_step_m", c.sample_step_m,
          "must be in [0.005, 1]");
  require(in(c.near_field_m, 0.0, 10.0), "near_field_m", c.near_field_m, "must be in [0, 10]");
  require(in(c.full_view_check_m, c.near_field_m + 1e-3, 100.0), "full_view_check_m",
          c.full_view_check_m, "must be in (near_field_m, 100]");
  require(in(c.max_curvature_per_m, 1e-3, 100.0), "max_curvature_per_m", c.max_curvature_per_m,
          "must be in (0, 100]");
  require(in(c.straight_tolerance_m, 0.0, 1.0), "straight_tolerance_m", c.straight_tolerance_m,
          "must be in [0, 1]");
}

CandidatePlanner::CandidatePlanner(const RobotConfig& robot, const PlanningConfig& config)
    : robot_(robot), config_(config) {
  validate(config_);
  if (!(robot_.width_m > 0.0) || !std::isfinite(robot_.width_m)) {
    throw std::invalid_argument("robot.width_m must be finite and > 0");
  }
  clearance_m_ = robot_.half_width_m() + config_.safety_margin_m;
  result_.candidates.reserve(config_.candidate_count + 64);
  obstacles_by_x_.reserve(4096);  // scan points + nearby memory: no allocation in steady state
}

Infeasibility CandidatePlanner::check(const Scan& scan, const CubicPath& k) const {
  if (max_path_curvature(k) > config_.max_curvature_per_m) return Infeasibility::kTooCurved;
  const FreeSpaceProfile& profile = scan.free_space;
  const double r2 = clearance_m_ * clearance_m_;
  const double fov_min = profile.bearing_min_rad;
  const double fov_max = profile.bearing_min_rad + profile.bearing_step_rad * profile.size();
  const int bins = static_cast<int>(profile.size());
  const int steps = std::max(1, static_cast<int>(std::ceil(k.x_end_m / config_.sample_step_m)));
  const std::vector<Vec2>& obstacles = obstacles_by_x_;
  const double window_m = clearance_m_ * (1.0 + 1e-9) + 1e-9;
  std::size_t near_begin = 0, near_end = 0;
  double last_x = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= steps; ++i) {
    const double x = k.x_end_m * i / steps;
    const Vec2 q(x, cubic_y(k, x));
    // Clear of every obstacle point inflated by half width + margin. The samples go forward in
    // x, so the window [near_begin, near_end) of the points with x within the clearance (plus a
    // pad against rounding) of the sample's only moves forward.
    if (x < last_x) near_begin = near_end = 0;  // a path turning back in x: start over
    last_x = x;
    while (near_begin < obstacles.size() && obstacles[near_begin].x() <= x - window_m) {
      ++near_begin;
    }
    near_end = std::max(near_end, near_begin);
    while (near_end < obstacles.size() && obstacles[near_end].x() < x + window_m) ++near_end;
    for (std::size_t j = near_begin; j < near_end; ++j) {
      if ((obstacles[j] - q).squaredNorm() < r2) return Infeasibility::kObstacle;
    }
    // Inside the observed field of view, swept disk included, beyond the near field.
    const Vec2 rel = q - profile.origin_base;
    const double r = rel.norm();
    if (r <= config_.near_field_m) continue;
    const double bearing = std::atan2(rel.y(), rel.x());
    const double to_edge = std::min(bearing - fov_min, fov_max - bearing);
    const double disk_m =
        clearance_m_ *
        std::clamp((r - config_.near_field_m) / (config_.full_view_check_m - config_.near_field_m),
                   0.0, 1.0);
    if (to_edge < 0.0) return Infeasibility::kOutsideView;
    if (to_edge < 0.5 * std::numbers::pi && r * std::sin(to_edge) < disk_m) {
      return Infeasibility::kOutsideView;
    }
    const double half_span = std::asin(std::min(1.0, disk_m / r));
    const int lo = std::clamp(
        static_cast<int>(std::floor((bearing - half_span - fov_min) / profile.bearing_step_rad)), 0,
        bins);
    const int hi = std::clamp(
        static_cast<int>(std::floor((bearing + half_span - fov_min) / profile.bearing_step_rad)) +
            1,
        0, bins);
    if (unobserved_prefix_[static_cast<std::size_t>(hi)] !=
        unobserved_prefix_[static_cast<std::size_t>(lo)]) {
      return Infeasibility::kUnobserved;
    }
  }
  return Infeasibility::kNone;
}

void CandidatePlanner::add_candidate(const Scan& scan, const Pose2& pose_map, const Vec2& end_base,
                                     bool from_gap, bool reaches_frontier) {
  Candidate c;
  c.end_base = end_base;
  c.bearing_rad = std::atan2(end_base.y(), end_base.x());
  c.from_gap = from_gap;
  c.reaches_frontier = reaches_frontier;
  if ((end_base - scan.free_space.origin_base).norm() < config_.min_end_range_m) {
    c.infeasible = Infeasibility::kTooShort;
  } else if (end_base.x() < 0.05) {
    c.infeasible = Infeasibility::kBehind;
  } else {
    // The free degree of freedom of Eq. 9: the end slope, a fraction of the end point's direction.
    const CubicPath local =
        make_cubic(Pose2{}, end_base, config_.end_slope_ratio * end_base.y() / end_base.x());
    c.infeasible = check(scan, local);
    c.path = local;
  }
  c.path.origin_map = pose_map;  // same coefficients: the cubic lives in the robot frame at t
  result_.candidates.push_back(c);
}

const PlanResult& CandidatePlanner::update(const Scan& scan, const Pose2& pose_map,
                                           std::span<const Vec2> memory_points_base) {
  memory_ = memory_points_base;
  if (!pose_map.is_finite()) {
    throw std::invalid_argument(
        "CandidatePlanner::update: pose_map is not finite (x " + std::to_string(pose_map.x_m) +
        ", y " + std::to_string(pose_map.y_m) + ", yaw " + std::to_string(pose_map.yaw_rad) + ")");
  }
  const FreeSpaceProfile& profile = scan.free_space;
  if (profile.observed.size() != profile.size()) {
    throw std::invalid_argument("CandidatePlanner::update: free_space.observed size " +
                                std::to_string(profile.observed.size()) + " != range_m size " +
                                std::to_string(profile.size()));
  }
  PlanResult& out = result_;
  out.candidates.clear();
  out.stuck = true;
  out.straight = false;
  out.fallback = false;
  out.chosen_index = out.run_begin = out.run_end = 0;
  out.max_curvature_per_m = 0.0;
  if (profile.size() == 0 || !(profile.bearing_step_rad > 0.0)) return out;  // blind: no view

  obstacles_by_x_.clear();
  // A point that is not finite never blocks (its distance test is false) and would break the
  // sort's ordering: it is left out.
  const auto keep = [&](const Vec2& p) {
    if (p.allFinite()) obstacles_by_x_.push_back(p);
  };
  for (const ScanPoint& o : scan.points) keep(o.point_base);
  for (const Vec2& p : memory_) keep(p);
  std::sort(obstacles_by_x_.begin(), obstacles_by_x_.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x(); });

  unobserved_prefix_.resize(profile.size() + 1);
  unobserved_prefix_[0] = 0;
  for (std::size_t k = 0; k < profile.size(); ++k) {
    unobserved_prefix_[k + 1] = unobserved_prefix_[k] + (profile.observed[k] ? 0 : 1);
  }

  // End points on the far edge of the view / the first obstacle, evenly in bearing (Line 5).
  const double span = profile.bearing_step_rad * static_cast<double>(profile.size());
  const double range_cap =
      std::min(config_.max_end_range_m, scan.range_limit_m > 0.0 ? scan.range_limit_m : 1e9);
  const std::size_t n = config_.candidate_count;
  for (std::size_t j = 0; j < n; ++j) {
    const double bearing =
        profile.bearing_min_rad + span * (static_cast<double>(j) + 0.5) / static_cast<double>(n);
    const std::size_t bin = std::min(
        profile.size() - 1,
        static_cast<std::size_t>((bearing - profile.bearing_min_rad) / profile.bearing_step_rad));
    // Nothing seen within the range in this direction: the end is on the far edge (a frontier).
    const bool open = profile.range_m[bin] >= range_cap - 1e-6;
    const double free_m = std::min(profile.range_m[bin], range_cap);
    // Farthest first; when that curve is infeasible, nearer end points on the same bearing (a
    // narrow passage is often reachable only by a curve that ends short of the far edge and
    // then continues straight along the bearing).
    const Vec2 dir(std::cos(bearing), std::sin(bearing));
    double end_range = std::max(0.0, free_m - clearance_m_);
    for (std::size_t attempt = 0;; ++attempt) {
      add_candidate(scan, pose_map, profile.origin_base + end_range * dir, false, open);
      const double nearer = end_range - config_.end_range_step_m;
      if (out.candidates.back().feasible() || attempt + 1 >= config_.end_range_attempts ||
          nearer < config_.min_end_range_m) {
        break;
      }
      out.candidates.pop_back();
      end_range = nearer;
    }
  }
  // The middle of every gap between consecutive obstacles wide enough for the robot.
  if (config_.gap_candidates) {
    for (std::size_t i = 0; i + 1 < scan.obstacles.size(); ++i) {
      const Vec2& a = scan.obstacles[i].left_vertex_base;
      const Vec2& b = scan.obstacles[i + 1].right_vertex_base;
      if ((b - a).norm() <= 2.0 * clearance_m_) continue;
      const Vec2 mid = 0.5 * (a + b);
      if ((mid - profile.origin_base).norm() > range_cap) continue;
      add_candidate(scan, pose_map, mid, true, true);
    }
  }
  std::sort(out.candidates.begin(), out.candidates.end(),
            [](const Candidate& l, const Candidate& r) { return l.bearing_rad < r.bearing_rad; });

  // Eq. 10: the largest contiguous run of eligible candidates in bearing order (ties: nearer
  // straight ahead). Eligible = feasible and reaching a frontier; when none is, feasible.
  bool any_frontier = false;
  for (const Candidate& c : out.candidates) any_frontier |= c.feasible() && c.reaches_frontier;
  out.fallback = !any_frontier;
  const auto eligible = [&](const Candidate& c) {
    return c.feasible() && (c.reaches_frontier || out.fallback);
  };
  std::size_t best_begin = 0, best_len = 0;
  double best_abs_bearing = 1e9;
  for (std::size_t i = 0; i < out.candidates.size();) {
    if (!eligible(out.candidates[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < out.candidates.size() && eligible(out.candidates[j])) ++j;
    const std::size_t len = j - i;
    const double mid_abs = std::abs(out.candidates[i + (len - 1) / 2].bearing_rad);
    if (len > best_len || (len == best_len && mid_abs < best_abs_bearing)) {
      best_begin = i;
      best_len = len;
      best_abs_bearing = mid_abs;
    }
    i = j;
  }
  memory_ = {};
  if (best_len == 0) return out;  // Line 6: no feasible candidate, the robot is stuck

  out.stuck = false;
  out.run_begin = best_begin;
  out.run_end = best_begin + best_len;
  // The middle one; with an even run, the one of the two middles nearer straight ahead.
  std::size_t chosen = best_begin + (best_len - 1) / 2;
  if (best_len % 2 == 0 && std::abs(out.candidates[chosen + 1].bearing_rad) <
                               std::abs(out.candidates[chosen].bearing_rad)) {
    ++chosen;
  }
  out.chosen_index = chosen;
  const Candidate& c = out.candidates[chosen];
  if (std::abs(c.end_base.y()) < config_.straight_tolerance_m) {
    out.straight = true;  // nothing to avoid: the line along the heading
    out.phi = make_line(pose_map);
    out.max_curvature_per_m = 0.0;
  } else {
    out.phi = c.path;
    out.max_curvature_per_m = max_path_curvature(c.path);
  }
  return out;
}

}  // namespace rb5
