#include "baselines/planner_factory.hpp"

#include <stdexcept>

#include "baselines/frontier/frontier_explorer.hpp"
#include "baselines/gap/gap_follower.hpp"
#include "baselines/rb5_planner.hpp"

namespace rb5::baselines {

const char* to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kRb5:
      return "rb5";
    case PlannerKind::kFrontier:
      return "frontier";
    case PlannerKind::kFrontierSpin:
      return "frontier-spin";
    case PlannerKind::kGap:
      return "gap";
  }
  return "?";
}

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"rb5", "frontier", "frontier-spin", "gap"};
  return names;
}

PlannerKind parse_planner_kind(const std::string& name) {
  if (name == "rb5") return PlannerKind::kRb5;
  if (name == "frontier") return PlannerKind::kFrontier;
  if (name == "frontier-spin") return PlannerKind::kFrontierSpin;
  if (name == "gap") return PlannerKind::kGap;
  throw std::invalid_argument("planner '" + name +
                              "' is not one of rb5, frontier, frontier-spin, gap");
}

std::unique_ptr<ExplorationPlanner> make_planner(const PlannerOptions& options,
                                                 const Config& core) {
  switch (options.kind) {
    case PlannerKind::kRb5:
      return std::make_unique<Rb5Planner>(core);
    case PlannerKind::kFrontier:
      return std::make_unique<FrontierExplorer>(core, options.frontier);
    case PlannerKind::kFrontierSpin: {
      FrontierConfig spin = options.frontier;
      spin.spin_at_goal = true;
      return std::make_unique<FrontierExplorer>(core, spin);
    }
    case PlannerKind::kGap:
      return std::make_unique<GapFollower>(core, options.gap);
  }
  throw std::invalid_argument("unknown planner kind");
}

}  // namespace rb5::baselines
