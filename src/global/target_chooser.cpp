// Frontier target choice (see target_chooser.hpp).
#include "global/target_chooser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb5 {

const char* to_string(ChoiceKind kind) {
  switch (kind) {
    case ChoiceKind::kTarget:
      return "target";
    case ChoiceKind::kHelpNeeded:
      return "help needed";
    case ChoiceKind::kRetry:
      return "retry";
    case ChoiceKind::kNothingLeft:
      return "nothing left";
  }
  return "?";
}

TargetChooser::TargetChooser(const GlobalConfig& config) : config_(config) {
  validate_global_config(config_);
  gain_.reserve(1024);
}

void TargetChooser::reanchor(const Pose2& correction) {
  if (has_target_) target_map_ = correction.to_parent(target_map_);
}

const TargetChoice& TargetChooser::choose(FrontierMap& frontier, TravelCostField& field,
                                          const ClearanceMap& clearance, const ExploredGrid& grid,
                                          const FailureMemory& memory,
                                          const ChoiceRequest& request) {
  choice_ = TargetChoice{};
  const std::vector<FrontierCluster>& clusters = frontier.clusters(config_.min_cluster_cells);
  choice_.clusters = clusters.size();
  if (clusters.empty()) {
    has_target_ = false;
    return choice_;
  }
  gain_.clear();
  double gain_max = 0.0;
  for (const FrontierCluster& c : clusters) {
    gain_.push_back(config_.gain_weight * std::min(c.size_m, config_.gain_cap_m));
    gain_max = std::max(gain_max, gain_.back());
  }
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  double best_u = kNone, current_u = kNone, near_u = kNone;
  GridIndex best_cell, current_cell, near_cell;
  std::size_t best_cluster = 0, current_cluster = 0, near_cluster = 0;
  double best_cost = 0.0, current_cost = 0.0, near_cost = 0.0;
  const double min_d2 = config_.min_target_distance_m * config_.min_target_distance_m;
  const double follow2 = config_.follow_radius_m * config_.follow_radius_m;
  double current_d2 = std::numeric_limits<double>::infinity();
  Retry retry;
  const int pocket_cells = unknown_pocket_cells(config_.min_unknown_m2, grid.cell_m());
  GridIndex cell;
  double cost = 0.0;
  while (field.next(cell, cost)) {
    // No cell settled from here on can beat the best (gain at most gain_max, cost only grows);
    // while the current target's frontier is unseen, it may still win by the switch margin.
    const double bound = gain_max - cost;
    const bool current_pending = has_target_ && current_u == kNone;
    if (bound < best_u && (!current_pending || bound + config_.switch_margin_m < best_u)) break;
    if (!frontier.is_frontier(cell)) continue;
    const int k = frontier.cluster_of(cell);
    if (k < 0 || !unknown_open_behind(grid, cell, pocket_cells, pocket_)) continue;
    const Vec2 c_map = grid.centre_of(cell);
    const double u =
        gain_[static_cast<std::size_t>(k)] - cost - memory.penalty_m(c_map, request.time_s);
    const double failures = memory.failures_near(c_map, request.time_s);
    if (failures >= config_.give_up_failures) {
      // Given up for now, not gone: kept for a retry when nothing fresh is left (a search with
      // no fresh target runs to the end, so the best one is found).
      if (u > retry.utility) retry = {u, cell, static_cast<std::size_t>(k), cost, failures};
      continue;
    }
    if ((c_map - request.robot_map).squaredNorm() < min_d2) {
      // In view or under the robot: the local planner's business, a target only if nothing
      // else is left.
      if (u > near_u)
        near_u = u, near_cell = cell, near_cluster = static_cast<std::size_t>(k), near_cost = cost;
      continue;
    }
    if (u > best_u) {
      best_u = u, best_cell = cell, best_cluster = static_cast<std::size_t>(k), best_cost = cost;
    }
    // The current target's frontier: the cell nearest the old target (not the best nearby: that
    // could be another frontier next to it).
    const double d2_target = (c_map - target_map_).squaredNorm();
    if (has_target_ && d2_target <= follow2 && d2_target < current_d2) {
      current_d2 = d2_target;
      current_u = u, current_cell = cell, current_cluster = static_cast<std::size_t>(k),
      current_cost = cost;
    }
  }
  choice_.settled_cells = field.settled().size();
  if (best_u == kNone && near_u != kNone) {
    best_u = near_u, best_cell = near_cell, best_cluster = near_cluster, best_cost = near_cost;
  }
  if (best_u == kNone) {
    has_target_ = false;
    choose_help(frontier, field, clearance, grid, memory, request);
    if (choice_.kind == ChoiceKind::kNothingLeft && retry.utility != kNone) {
      choose_retry(retry, clusters, grid, request);
    }
    return choice_;
  }
  // Hysteresis: keep following the current target's frontier unless the best beats it by the
  // margin.
  if (current_u != kNone && current_u + config_.switch_margin_m >= best_u) {
    best_u = current_u, best_cell = current_cell, best_cluster = current_cluster,
    best_cost = current_cost;
    choice_.kept_current = true;
  }
  choice_.kind = ChoiceKind::kTarget;
  choice_.target_cell = best_cell;
  choice_.target_map = grid.centre_of(best_cell);
  choice_.utility = best_u;
  choice_.travel_cost_m = best_cost;
  choice_.cluster_size_m = clusters[best_cluster].size_m;
  has_target_ = true;
  target_map_ = choice_.target_map;
  return choice_;
}

void TargetChooser::choose_retry(const Retry& retry, const std::vector<FrontierCluster>& clusters,
                                 const ExploredGrid& grid, const ChoiceRequest& request) {
  choice_.kind = ChoiceKind::kRetry;
  choice_.target_cell = retry.cell;
  choice_.target_map = grid.centre_of(retry.cell);
  choice_.utility = retry.utility;
  choice_.travel_cost_m = retry.cost_m;
  choice_.cluster_size_m = clusters[retry.cluster].size_m;
  // Every remembered failure halves with the same half-life, so their sum does too.
  choice_.retry_at_s = request.time_s + config_.memory_half_life_s *
                                            std::log2(retry.failures / config_.give_up_failures);
}

void TargetChooser::choose_help(FrontierMap& frontier, TravelCostField& field,
                                const ClearanceMap& clearance, const ExploredGrid& grid,
                                const FailureMemory& memory, const ChoiceRequest& request) {
  // Nothing fresh reachable: the nearest (straight line) frontier cell of a cluster worth a
  // person's help and not asked for already is what help is needed for. A frontier given up
  // (failed approaches) is one a person can help with too: given up is not done.
  field.run_to_end();
  choice_.settled_cells = field.settled().size();
  const std::vector<FrontierCluster>& clusters = frontier.clusters(config_.min_cluster_cells);
  double best_d2 = std::numeric_limits<double>::infinity();
  bool found = false;
  const int pocket_cells = unknown_pocket_cells(config_.min_unknown_m2, grid.cell_m());
  for (const GridIndex& c : frontier.cells()) {
    const int k = frontier.cluster_of(c);
    if (k < 0 || clusters[static_cast<std::size_t>(k)].size_m < config_.help_min_size_m) continue;
    const Vec2 c_map = grid.centre_of(c);
    const double d2 = (c_map - request.robot_map).squaredNorm();
    if (d2 >= best_d2 || clearance.clearance_m(c) < request.body_clearance_m) continue;
    if (memory.help_requested(c_map, request.help_reason, request.time_s) ||
        !unknown_open_behind(grid, c, pocket_cells, pocket_)) {
      continue;
    }
    best_d2 = d2;
    choice_.target_cell = c;
    choice_.target_map = c_map;
    choice_.cluster_size_m = clusters[static_cast<std::size_t>(k)].size_m;
    found = true;
  }
  if (!found) return;  // kNothingLeft
  choice_.kind = ChoiceKind::kHelpNeeded;
  // Where to ask from: not a spot the robot was stuck in and a person just drove it out of
  // (kth_50010535: asked at (10.3, 5.5), driven out, sent back to 0.4 m from there to ask for
  // the frontier beside it, held again). Checked only for a cell nearer than the best so far.
  double best = std::numeric_limits<double>::infinity();
  for (const GridIndex& s : field.settled()) {
    if (clearance.clearance_m(s) < request.stand_clearance_m) continue;
    const Vec2 s_map = grid.centre_of(s);
    const double d2 = (s_map - choice_.target_map).squaredNorm();
    if (d2 < request.view_min_m * request.view_min_m) continue;
    if (d2 < best && !memory.stuck_near(s_map, request.time_s))
      best = d2, choice_.approach_cell = s;
  }
  if (std::isfinite(best)) {
    choice_.has_approach = true;
    choice_.approach_map = grid.centre_of(choice_.approach_cell);
  }
}

}  // namespace rb5
