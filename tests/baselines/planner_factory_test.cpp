// `--planner` names: every name parses to its planner and back, and the planner made reports it.
#include "baselines/planner_factory.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rb5::baselines {
namespace {

TEST(PlannerFactory, EveryNameMakesThePlannerOfThatName) {
  const Config core;
  for (const std::string& name : planner_names()) {
    PlannerOptions options;
    options.kind = parse_planner_kind(name);
    EXPECT_EQ(to_string(options.kind), name);
    EXPECT_EQ(make_planner(options, core)->name(), name);
  }
  EXPECT_EQ(parse_planner_kind("frontier-spin"), PlannerKind::kFrontierSpin);
}

TEST(PlannerFactory, AnUnknownNameIsRefusedWithTheList) {
  try {
    parse_planner_kind("explore_lite");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'explore_lite'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frontier-spin"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rb5::baselines
