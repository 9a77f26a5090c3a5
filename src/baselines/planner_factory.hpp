// `--planner rb5|frontier|frontier-spin|gap`: the exploration decision a simulated run uses.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "baselines/common/exploration_planner.hpp"
#include "baselines/frontier/frontier_config.hpp"
#include "baselines/gap/gap_config.hpp"
#include "config/config.hpp"

namespace rb5::baselines {

/// kFrontierSpin: explore_lite + move_base as `frontier`, plus a full turn in place at the start
/// and at each goal reached (FrontierConfig::spin_at_goal), an opt-in variant.
enum class PlannerKind { kRb5, kFrontier, kFrontierSpin, kGap };
const char* to_string(PlannerKind kind);
/// One of planner_names(); throws std::invalid_argument naming the value otherwise.
PlannerKind parse_planner_kind(const std::string& name);
/// Every `--planner` value, in PlannerKind's order.
const std::vector<std::string>& planner_names();

struct PlannerOptions {
  PlannerKind kind = PlannerKind::kRb5;
  FrontierConfig frontier;
  GapConfig gap;
};

/// Throws std::invalid_argument on a bad configuration.
std::unique_ptr<ExplorationPlanner> make_planner(const PlannerOptions& options, const Config& core);

}  // namespace rb5::baselines
