#include "baselines/frontier/path_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "path/path_factory.hpp"

namespace rb5::baselines {

void validate(const PathTrackerParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("frontier planner: " + what);
  };
  if (!(p.xy_goal_tolerance_m > 0.0 && p.xy_goal_tolerance_m <= 2.0))
    bad("xy_goal_tolerance_m must be in (0, 2] m");
  if (!(p.yaw_goal_tolerance_rad > 0.0 && p.yaw_goal_tolerance_rad <= 3.2))
    bad("yaw_goal_tolerance_rad must be in (0, 3.2] rad");
  if (!(p.waypoint_tolerance_m > 0.0 && p.waypoint_tolerance_m <= 3.0))
    bad("waypoint_tolerance_m must be in (0, 3] m");
  if (!(p.lookahead_m > 0.0 && p.lookahead_m <= 3.0)) bad("lookahead_m must be in (0, 3] m");
  if (!(p.min_in_place_turn_radps > 0.0 && p.min_in_place_turn_radps <= 5.0))
    bad("min_in_place_turn_radps must be in (0, 5] rad/s");
  if (!(p.goal_turn_gain > 0.0 && p.goal_turn_gain <= 20.0))
    bad("goal_turn_gain must be in (0, 20] 1/s");
}

PathTracker::PathTracker(const PathTrackerParams& params, const RobotConfig& robot,
                         const ControlConfig& control)
    : params_(params), robot_(robot), control_(control), controller_(robot, control) {
  validate(params_);
}

void PathTracker::set_plan(const std::vector<Vec2>& waypoints_map, const Vec2& goal_map,
                           double goal_yaw_rad) {
  plan_ = waypoints_map;
  // The goal itself ends the plan, so that it is never passed by the waypoint tolerance.
  if (plan_.empty() || (plan_.back() - goal_map).norm() > 1e-9) plan_.push_back(goal_map);
  goal_map_ = goal_map;
  goal_yaw_rad_ = goal_yaw_rad;
  waypoint_ = 0;
}

void PathTracker::reanchor(const Pose2& correction) {
  for (Vec2& p : plan_) p = correction.to_parent(p);
  goal_map_ = correction.to_parent(goal_map_);
  goal_yaw_rad_ = wrap_angle(goal_yaw_rad_ + correction.yaw_rad);
}

TrackerStep PathTracker::step(const Pose2& pose_map, double dt_s) {
  TrackerStep out;
  if (plan_.empty()) return out;
  const Vec2 p = pose_map.position();
  if ((goal_map_ - p).norm() <= params_.xy_goal_tolerance_m) {
    const double error = wrap_angle(goal_yaw_rad_ - pose_map.yaw_rad);
    if (std::abs(error) <= params_.yaw_goal_tolerance_rad) {
      out.reached = true;
      return out;
    }
    const double top = std::max(params_.min_in_place_turn_radps, robot_.max_turn_rate_radps);
    const double rate =
        std::clamp(params_.goal_turn_gain * std::abs(error), params_.min_in_place_turn_radps, top);
    out.command = {0.0, std::copysign(rate, error)};
  } else {
    // The nearest waypoint a little way along the plan (a cut corner leaves waypoints that
    // were never passed within the tolerance behind), then those passed within the tolerance.
    double best = (plan_[waypoint_] - p).norm(), along = 0.0;
    for (std::size_t k = waypoint_ + 1; k < plan_.size() && along <= 2.0 * params_.lookahead_m;
         ++k) {
      along += (plan_[k] - plan_[k - 1]).norm();
      const double d = (plan_[k] - p).norm();
      if (d < best) {
        best = d;
        waypoint_ = k;
      }
    }
    while (waypoint_ + 1 < plan_.size() &&
           (plan_[waypoint_] - p).norm() < params_.waypoint_tolerance_m) {
      ++waypoint_;
    }
    std::size_t aim = waypoint_;
    while (aim + 1 < plan_.size() && (plan_[aim + 1] - p).norm() <= params_.lookahead_m) ++aim;
    controller_.set_path(make_line(p, plan_[aim]), 1.0, control_.k_e_sharp);
    out.command =
        controller_.update({pose_map, dt_s, std::numeric_limits<double>::infinity()}).command;
  }
  out.command = saturate_skid_steer(out.command, robot_, control_.track_width_m);
  return out;
}

}  // namespace rb5::baselines
