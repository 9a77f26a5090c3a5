// The livelock watchdog (Explorer::watchdog): a robot held in place, every command refused (here
// the test never moves it, as the safety filter did on mine_edgar facing a wall), asks for help
// within explorer.help_after_s; it does not give up one target after another without asking.
#include <gtest/gtest.h>

#include "../core/planning/synthetic_scan.hpp"
#include "config/config.hpp"
#include "explorer/explorer.hpp"
#include "global/global_layer.hpp"

namespace rb5 {
namespace {

// A straight corridor, closed behind the robot: frontiers ahead, reachable along the grid.
std::vector<test::Segment> corridor() {
  return {{{-2.0, 1.2}, {60.0, 1.2}}, {{-2.0, -1.2}, {60.0, -1.2}}, {{-2.0, -1.2}, {-2.0, 1.2}}};
}

TEST(ExplorerWatchdog, HeldInPlaceAsksForHelpInsteadOfChoosingTargetsForever) {
  Config config;
  config.global.enabled = true;  // the held-in-place rule is the global layer's watchdog
  // A window that ends while a trip is under way (here the second trip, 23-33 s): the old
  // watchdog gave that target up and chose another instead of asking.
  config.explorer.help_after_s = 30.0;
  const double help_after_s = config.explorer.help_after_s;
  Explorer explorer(config);
  const Pose2 pose;  // never moves: every command it sends is refused
  constexpr double kPlanS = 0.5, kTickS = 0.1;
  double asked_at_s = -1.0;
  bool travelled = false;
  for (double t = 0.0; t < 3.0 * help_after_s && asked_at_s < 0.0; t += kPlanS) {
    const ExplorerOutput& out = explorer.update(test::make_scan(corridor(), pose), pose, t);
    travelled = travelled || out.state == ExplorerState::kTravelling;
    if (out.state == ExplorerState::kStuck) asked_at_s = t;
    for (double c = t; c < t + kPlanS - 1e-9; c += kTickS) explorer.control(pose, c);
  }
  EXPECT_TRUE(travelled);  // the global layer did choose targets meanwhile
  ASSERT_GE(asked_at_s, 0.0) << "never asked for help in " << 3.0 * help_after_s << " s";
  EXPECT_LE(asked_at_s, help_after_s + 2.0 * kPlanS);
  EXPECT_EQ(explorer.output().stuck_reason, StuckReason::kNoFeasiblePath);
}

TEST(ExplorerWatchdog, TripsThatNeverMovedTheRobotDoNotGiveTheirTargetsUp) {
  // As above: held where it stands, the robot sets out for frontier after frontier and none of
  // the trips moves it. That is the place's fault, not the targets': at most the trip under way
  // when it asks is remembered as failed (old code: every trip, so the frontiers around were
  // given up and help needed for them later).
  Config config;
  config.global.enabled = true;
  config.explorer.help_after_s = 40.0;
  Explorer explorer(config);
  const Pose2 pose;
  constexpr double kPlanS = 0.5, kTickS = 0.1;
  int trips = 0;
  ExplorerState last = ExplorerState::kExploring;
  for (double t = 0.0; t < 3.0 * config.explorer.help_after_s; t += kPlanS) {
    const ExplorerOutput& out = explorer.update(test::make_scan(corridor(), pose), pose, t);
    trips += out.state == ExplorerState::kTravelling && last != ExplorerState::kTravelling;
    last = out.state;
    if (out.state == ExplorerState::kStuck) break;
    for (double c = t; c < t + kPlanS - 1e-9; c += kTickS) explorer.control(pose, c);
  }
  ASSERT_EQ(explorer.state(), ExplorerState::kStuck);
  EXPECT_GE(trips, 2) << "the layer chose targets meanwhile";
  int failed = 0, stuck = 0;
  for (const FailureEntry& e : explorer.global_layer().memory().entries()) {
    failed += e.kind == FailureKind::kApproachFailed;
    stuck += e.kind == FailureKind::kStuckHere;
  }
  EXPECT_LE(failed, 1) << trips << " trips";
  EXPECT_EQ(stuck, 1) << "the place where it was held is remembered";
}

}  // namespace
}  // namespace rb5
