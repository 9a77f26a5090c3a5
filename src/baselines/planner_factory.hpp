// `--planner rb5|frontier|gap`: the exploration decision a simulated run uses.
#pragma once

#include <memory>
#include <string>

#include "baselines/common/exploration_planner.hpp"
#include "baselines/frontier/frontier_config.hpp"
#include "baselines/gap/gap_config.hpp"
#include "config/config.hpp"

namespace rb5::baselines {

enum class PlannerKind { kRb5, kFrontier, kGap };
const char* to_string(PlannerKind kind);
/// "rb5", "frontier" or "gap"; throws std::invalid_argument naming the value otherwise.
PlannerKind parse_planner_kind(const std::string& name);

struct PlannerOptions {
  PlannerKind kind = PlannerKind::kRb5;
  FrontierConfig frontier;
  GapConfig gap;
};

/// Throws std::invalid_argument on a bad configuration.
std::unique_ptr<ExplorationPlanner> make_planner(const PlannerOptions& options, const Config& core);

}  // namespace rb5::baselines
