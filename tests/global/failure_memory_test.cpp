// FailureMemory: penalties decay by half-lives, are local, follow a SLAM correction; help is
// remembered by place and reason.
#include "global/failure_memory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace rb5 {
namespace {

TEST(FailureMemory, PenaltyHalvesEveryHalfLifeAndStaysLocal) {
  GlobalConfig c;
  FailureMemory m(c);
  m.record(Vec2(1.0, 1.0), FailureKind::kApproachFailed, 0, 100.0);
  EXPECT_DOUBLE_EQ(m.penalty_m(Vec2(1.0, 1.0), 100.0), c.failure_penalty_m);
  EXPECT_NEAR(m.penalty_m(Vec2(1.5, 1.0), 100.0 + c.memory_half_life_s), 0.5 * c.failure_penalty_m,
              1e-9);
  EXPECT_NEAR(m.penalty_m(Vec2(1.0, 1.0), 100.0 + 3.0 * c.memory_half_life_s),
              c.failure_penalty_m / 8.0, 1e-9);
  EXPECT_EQ(m.penalty_m(Vec2(1.0 + c.memory_radius_m + 0.01, 1.0), 100.0), 0.0);
  EXPECT_NEAR(m.failures_near(Vec2(1.0, 1.0), 100.0 + c.memory_half_life_s), 0.5, 1e-12);
  // Help costs more than a failed approach.
  m.record(Vec2(5.0, 5.0), FailureKind::kHelpRequested, 2, 100.0);
  EXPECT_DOUBLE_EQ(m.penalty_m(Vec2(5.0, 5.0), 100.0), c.help_penalty_m);
  EXPECT_EQ(m.failures_near(Vec2(5.0, 5.0), 100.0), 0.0);
}

TEST(FailureMemory, HelpIsRememberedByPlaceAndReason) {
  GlobalConfig c;
  FailureMemory m(c);
  m.record(Vec2(26.4, 26.8), FailureKind::kHelpRequested, 1, 0.0);
  EXPECT_TRUE(m.help_requested(Vec2(26.9, 27.0), 1, 60.0));
  EXPECT_FALSE(m.help_requested(Vec2(26.9, 27.0), 2, 60.0)) << "another reason";
  EXPECT_FALSE(m.help_requested(Vec2(30.0, 27.0), 1, 60.0)) << "another place";
  EXPECT_FALSE(m.help_requested(Vec2(26.4, 26.8), 1, c.help_repeat_after_s + 1.0)) << "long ago";
  EXPECT_EQ(m.help_requests_near(Vec2(26.4, 26.8)), 1U);
}

TEST(FailureMemory, FollowsASlamCorrectionAndKeepsItsCapacity) {
  GlobalConfig c;
  c.memory_capacity = 3;
  FailureMemory m(c);
  for (int k = 0; k < 5; ++k) m.record(Vec2(k, 0.0), FailureKind::kApproachFailed, 0, k);
  ASSERT_EQ(m.entries().size(), 3U);
  EXPECT_EQ(m.entries().front().place_map.x(), 2.0) << "the oldest were dropped";
  m.reanchor(Pose2{1.0, 2.0, 0.0});
  EXPECT_GT(m.penalty_m(Vec2(3.0, 2.0), 4.0), 0.0);
  EXPECT_EQ(m.penalty_m(Vec2(3.0, 0.0), 4.0), 0.0);
  m.record(Vec2(std::nan(""), 0.0), FailureKind::kApproachFailed, 0, 5.0);
  EXPECT_EQ(m.entries().back().time_s, 4.0) << "a non-finite place is not remembered";
}

TEST(FailureMemory, StuckPlacesDecayAndCostNoFrontierPenalty) {
  GlobalConfig c;
  FailureMemory m(c);
  m.record(Vec2(2.0, 3.0), FailureKind::kStuckHere, 0, 10.0);
  m.record(Vec2(9.0, 9.0), FailureKind::kApproachFailed, 0, 10.0);
  std::vector<std::pair<Vec2, double>> places;
  m.stuck_places(10.0 + c.memory_half_life_s, 20.0, places);
  ASSERT_EQ(places.size(), 1U);
  EXPECT_EQ(places[0].first, Vec2(2.0, 3.0));
  EXPECT_NEAR(places[0].second, 10.0, 1e-9);  // one half-life: half the weight
  // Not a frontier penalty nor a failed approach: only routes through it cost more.
  EXPECT_EQ(m.penalty_m(Vec2(2.0, 3.0), 10.0), 0.0);
  EXPECT_EQ(m.failures_near(Vec2(2.0, 3.0), 10.0), 0.0);
  m.reanchor(Pose2{1.0, 0.0, 0.0});
  m.stuck_places(10.0, 20.0, places);
  EXPECT_EQ(places[0].first, Vec2(3.0, 3.0));
}

}  // namespace
}  // namespace rb5
