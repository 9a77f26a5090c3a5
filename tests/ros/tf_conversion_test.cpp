// tf <-> rb5 frames: planar poses and the camera mount, checked against the optical-frame
// convention Perception uses (optical z forward, pitched down by pitch_down_rad).
#include "ros/tf_conversion.hpp"

#include <gtest/gtest.h>
#include <tf2/LinearMath/Transform.h>

namespace rb5::ros1 {
namespace {

tf2::Transform tf_of(const geometry_msgs::Transform& t) {
  return tf2::Transform(tf2::Quaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w),
                        tf2::Vector3(t.translation.x, t.translation.y, t.translation.z));
}

TEST(TfConversion, PoseRoundTrip) {
  const Pose2 p{1.5, -2.0, 2.9};
  const Pose2 q = pose_from_transform(transform_from_pose(p));
  EXPECT_NEAR(q.x_m, 1.5, 1e-12);
  EXPECT_NEAR(q.y_m, -2.0, 1e-12);
  EXPECT_NEAR(q.yaw_rad, 2.9, 1e-12);
}

TEST(TfConversion, CameraMountMatchesPerceptionsOpticalConvention) {
  CameraExtrinsics e;
  e.x_m = 0.25;
  e.y_m = -0.05;
  e.z_m = 0.45;
  e.pitch_down_rad = deg_to_rad(13.0);
  e.yaw_rad = deg_to_rad(10.0);
  const tf2::Transform t = tf_of(transform_from_extrinsics(e));
  // A point 1 m along the optical axis: ahead, turned left by yaw and below the camera by pitch.
  const tf2::Vector3 p = t * tf2::Vector3(0, 0, 1);
  const double c = std::cos(e.pitch_down_rad), s = std::sin(e.pitch_down_rad);
  EXPECT_NEAR(p.x(), 0.25 + c * std::cos(e.yaw_rad), 1e-9);
  EXPECT_NEAR(p.y(), -0.05 + c * std::sin(e.yaw_rad), 1e-9);
  EXPECT_NEAR(p.z(), 0.45 - s, 1e-9);
  // Optical y is down (before pitch): a point 1 m "below" in the image is lower.
  EXPECT_LT((t * tf2::Vector3(0, 1, 0)).z(), 0.45 - 0.9);

  const auto back = extrinsics_from_transform(transform_from_extrinsics(e));
  ASSERT_TRUE(back.extrinsics) << back.error;
  EXPECT_NEAR(back.extrinsics->pitch_down_rad, e.pitch_down_rad, 1e-9);
  EXPECT_NEAR(back.extrinsics->yaw_rad, e.yaw_rad, 1e-9);
  EXPECT_NEAR(back.extrinsics->z_m, 0.45, 1e-12);
}

TEST(TfConversion, RolledOrBrokenCameraMountIsRefused) {
  CameraExtrinsics e;
  auto t = transform_from_extrinsics(e);
  tf2::Quaternion roll;
  roll.setRPY(0.0, 0.0, deg_to_rad(10.0));  // about the optical z axis
  const tf2::Quaternion q =
      tf2::Quaternion(t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w) * roll;
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  const auto out = extrinsics_from_transform(t);
  EXPECT_FALSE(out.extrinsics);
  EXPECT_NE(out.error.find("rolled 10.0"), std::string::npos) << out.error;

  auto zero = transform_from_extrinsics(e);
  zero.rotation = geometry_msgs::Quaternion();
  zero.rotation.w = 0.0;
  EXPECT_FALSE(extrinsics_from_transform(zero).extrinsics);
  auto nan = transform_from_extrinsics(e);
  nan.translation.x = std::nan("");
  EXPECT_NE(extrinsics_from_transform(nan).error.find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace rb5::ros1
