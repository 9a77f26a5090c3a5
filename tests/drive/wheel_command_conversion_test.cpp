#include "drive/wheel_command_conversion.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace rb5 {
namespace {

TEST(WheelCommandConversion, SiToFixedPointRoundedAndSaturated) {
  auto v = to_drive_velocity({0.2504, -0.8006});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->linear_mmps, 250);
  EXPECT_EQ(v->angular_mradps, -801);
  v = to_drive_velocity({100.0, -100.0});
  ASSERT_TRUE(v);
  EXPECT_EQ(v->linear_mmps, 32767);
  EXPECT_EQ(v->angular_mradps, -32767);
  EXPECT_FALSE(to_drive_velocity({std::numeric_limits<double>::quiet_NaN(), 0.0}));
  EXPECT_FALSE(to_drive_velocity({0.0, std::numeric_limits<double>::infinity()}));
}

TEST(WheelCommandConversion, SidesClampedToFullDuty) {
  auto s = to_drive_sides(0.5, -2.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->left, 5000);
  EXPECT_EQ(s->right, -10000);
  EXPECT_FALSE(to_drive_sides(std::numeric_limits<double>::quiet_NaN(), 0.0));
}

}  // namespace
}  // namespace rb5
