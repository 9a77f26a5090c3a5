// The global layer's glue (see global_layer.hpp).
#include "global/global_layer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5 {

namespace {

const RobotBody& checked(const RobotBody& body) {
  const auto require = [](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      throw std::invalid_argument(std::string("GlobalLayer: ") + name +
                                  " must be finite and > 0, got " + std::to_string(v));
    }
  };
  require(body.half_width_m, "half_width_m");
  require(body.stand_clearance_m, "stand_clearance_m");
  require(body.body_clearance_m, "body_clearance_m");
  if (!std::isfinite(body.view_min_m) || body.view_min_m < 0.0) {
    throw std::invalid_argument("GlobalLayer: view_min_m must be finite and >= 0, got " +
                                std::to_string(body.view_min_m));
  }
  return body;
}

// Distances that matter: the path's preference and limits, the stand clearance.
double clearance_cap(const GlobalConfig& c, const RobotBody& b) {
  return std::max({c.prefer_clearance_m, b.half_width_m + c.path_margin_m, b.stand_clearance_m,
                   b.body_clearance_m, 0.1}) +
         0.1;
}

}  // namespace

GlobalLayer::GlobalLayer(const GlobalConfig& config, const RobotBody& body)
    : config_(config),
      body_(checked(body)),
      clearance_(clearance_cap(config, body)),
      memory_(config),
      chooser_(config) {
  params_.min_clearance_m = body_.half_width_m + config_.path_margin_m;
  params_.prefer_clearance_m = config_.prefer_clearance_m;
  params_.centre_weight = config_.centre_weight;
  params_.start_free_radius_m = config_.start_free_radius_m;
  params_.avoid_radius_m = config_.memory_radius_m;
  params_.avoid_map.reserve(static_cast<std::size_t>(config_.memory_capacity));
  path_map_.reserve(4096);
}

void GlobalLayer::update(const ExploredGrid& grid) {
  if (grid.empty()) return;
  frontier_.update(grid);
  clearance_.update(grid);
}

const TargetChoice& GlobalLayer::choose(const ExploredGrid& grid, const Vec2& robot_map,
                                        double time_s, int help_reason) {
  path_map_.clear();
  ChoiceRequest request;
  request.robot_map = robot_map;
  request.time_s = time_s;
  request.stand_clearance_m = body_.stand_clearance_m;
  request.body_clearance_m = body_.body_clearance_m;
  request.view_min_m = body_.view_min_m;
  request.help_reason = help_reason;
  memory_.stuck_places(time_s, config_.stuck_avoid_weight, params_.avoid_map);
  field_.begin(grid, clearance_, robot_map, params_);
  const TargetChoice& choice =
      chooser_.choose(frontier_, field_, clearance_, grid, memory_, request);
  if (choice.kind == ChoiceKind::kTarget || choice.kind == ChoiceKind::kRetry) {
    field_.path_to(choice.target_cell, path_map_);
  } else if (choice.kind == ChoiceKind::kHelpNeeded && choice.has_approach) {
    field_.path_to(choice.approach_cell, path_map_);
  }
  thin_path();
  return choice;
}

void GlobalLayer::thin_path() {
  if (path_map_.size() < 2) return;
  // Keep a waypoint every waypoint_spacing_m of path, and the goal.
  std::size_t kept = 1;
  double along = 0.0;
  for (std::size_t i = 1; i < path_map_.size(); ++i) {
    along += (path_map_[i] - path_map_[i - 1]).norm();
    if (along >= config_.waypoint_spacing_m || i + 1 == path_map_.size()) {
      path_map_[kept++] = path_map_[i];
      along = 0.0;
    }
  }
  path_map_.resize(kept);
  // The first entry is the robot's own cell: not a waypoint to drive to.
  path_map_.erase(path_map_.begin());
}

void GlobalLayer::on_pose_correction(const Pose2& correction) {
  memory_.reanchor(correction);
  chooser_.reanchor(correction);
  for (Vec2& p : path_map_) p = correction.to_parent(p);
  frontier_.request_rebuild();
  clearance_.request_rebuild();
}

}  // namespace rb5
