// The SLAM-like pose: drift grows with distance; loop closures jump back toward the truth.
#include "sim/pose_source.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rb5::sim {
namespace {

// Drives straight along +x in 1 cm steps for `metres`, returns the final position error.
double error_after(PoseSource& source, double metres, Pose2& truth) {
  for (int k = 0; k < static_cast<int>(metres * 100.0); ++k) {
    truth.x_m += 0.01;
    source.update(truth);
  }
  return source.position_error_m();
}

TEST(PoseSource, PerfectIsTheTruth) {
  PoseSource source(PoseMode::kPerfect, SlamDriftConfig{}, Pose2{1.0, 2.0, 0.3}, 1);
  const Pose2 truth{5.0, -1.0, 1.0};
  const Pose2& est = source.update(truth);
  EXPECT_DOUBLE_EQ(est.x_m, 5.0);
  EXPECT_DOUBLE_EQ(est.yaw_rad, 1.0);
  EXPECT_FALSE(source.jumped());
}

TEST(PoseSource, DriftGrowsWithDistance) {
  SlamDriftConfig config;
  config.random_closure_per_m = 0.0;  // straight line: no revisits either
  double short_sum = 0.0, long_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    PoseSource source(PoseMode::kSlam, config, Pose2{}, seed);
    Pose2 truth;
    short_sum += error_after(source, 5.0, truth);
    long_sum += error_after(source, 45.0, truth);  // at 50 m
    EXPECT_EQ(source.loop_closures(), 0);
  }
  EXPECT_GT(short_sum / 20.0, 0.005);
  EXPECT_GT(long_sum, 3.0 * short_sum);  // grows faster than sqrt: yaw error integrates
  EXPECT_LT(long_sum / 20.0, 2.0);       // but stays SLAM-like (metres, not tens of metres)
}

TEST(PoseSource, LoopClosureJumpsBackTowardTheTruth) {
  SlamDriftConfig config;
  config.random_closure_per_m = 0.0;
  config.closure_probability = 1.0;
  config.yaw_bias_per_m = 0.003;  // drift fast enough to see the jump
  PoseSource source(PoseMode::kSlam, config, Pose2{}, 5);
  Pose2 truth;
  error_after(source, 20.0, truth);  // out ...
  ASSERT_EQ(source.loop_closures(), 0);
  const double before = source.position_error_m();
  ASSERT_GT(before, 0.05);
  // ... and back to where it started: a place seen 20+ m of travel ago.
  bool jumped = false;
  double error_before_jump = 0.0, error_after_jump = 0.0;
  for (int k = 0; k < 2000 && !jumped; ++k) {
    truth.x_m -= 0.01;
    error_before_jump = source.position_error_m();
    source.update(truth);
    if (source.jumped()) {
      jumped = true;
      error_after_jump = source.position_error_m();
    }
  }
  ASSERT_TRUE(jumped);
  EXPECT_EQ(source.loop_closures(), 1);
  EXPECT_LT(error_after_jump, 0.3 * error_before_jump);
}

}  // namespace
}  // namespace rb5::sim
