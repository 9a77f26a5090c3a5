// Loop closures from map -> odom: small graph updates pass, a jump over a threshold is reported.
#include "ros/map_odom_jump.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rb5::ros1 {
namespace {

TEST(MapOdomJump, SmallUpdatesPassJumpsAreReported) {
  MapOdomJumpDetector d({0.10, 0.05});
  EXPECT_FALSE(d.update({0.0, 0.0, 0.0}));  // the first sample has nothing to compare with
  EXPECT_FALSE(d.update({0.05, 0.0, 0.01}));
  const auto jump = d.update({5.05, 0.0, 0.01});
  ASSERT_TRUE(jump);
  EXPECT_NEAR(jump->translation_m, 5.0, 1e-9);
  EXPECT_NE(describe(*jump).find("jumped 5.00 m"), std::string::npos);
  EXPECT_FALSE(d.update({5.05, 0.0, 0.02}));
  const auto turn = d.update({5.05, 0.0, 0.2});
  ASSERT_TRUE(turn);
  EXPECT_NEAR(turn->rotation_rad, 0.18, 1e-9);
  // Wrapping: -pi+0.01 to pi-0.01 is 0.02 rad, not 2 pi.
  MapOdomJumpDetector w({0.10, 0.05});
  w.update({0.0, 0.0, -M_PI + 0.01});
  EXPECT_FALSE(w.update({0.0, 0.0, M_PI - 0.01}));
  EXPECT_FALSE(w.update({std::nan(""), 0.0, 0.0}));
}

TEST(MapOdomJump, ThresholdsAreValidated) {
  EXPECT_THROW(MapOdomJumpDetector({0.0, 0.05}), std::invalid_argument);
  EXPECT_THROW(MapOdomJumpDetector({0.1, 4.0}), std::invalid_argument);
}

}  // namespace
}  // namespace rb5::ros1
