#include "ros/tf_conversion.hpp"

#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rb5::ros1 {
namespace {

tf2::Quaternion quaternion_of(const geometry_msgs::Quaternion& q) {
  return {q.x, q.y, q.z, q.w};
}

geometry_msgs::Quaternion message_of(const tf2::Quaternion& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

// Optical (z forward, x right, y down) axes in a body frame (x forward, y left, z up).
const tf2::Matrix3x3 kBodyFromOptical(0, 0, 1,   //
                                      -1, 0, 0,  //
                                      0, -1, 0);

}  // namespace

Pose2 pose_from_transform(const geometry_msgs::Transform& t) {
  const auto& q = t.rotation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {t.translation.x, t.translation.y, yaw};
}

geometry_msgs::Transform transform_from_pose(const Pose2& pose) {
  geometry_msgs::Transform t;
  t.translation.x = pose.x_m;
  t.translation.y = pose.y_m;
  t.translation.z = 0.0;
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, pose.yaw_rad);
  t.rotation = message_of(q);
  return t;
}

ExtrinsicsConversion extrinsics_from_transform(const geometry_msgs::Transform& t) {
  ExtrinsicsConversion out;
  const auto& p = t.translation;
  const auto& r = t.rotation;
  for (double v : {p.x, p.y, p.z, r.x, r.y, r.z, r.w}) {
    if (!std::isfinite(v)) {
      out.error = "camera mount transform is not finite";
      return out;
    }
  }
  tf2::Quaternion q = quaternion_of(r);
  if (q.length2() < 1e-12) {
    out.error = "camera mount rotation is a zero quaternion";
    return out;
  }
  q.normalize();
  const tf2::Matrix3x3 rot(q);
  const tf2::Vector3 axis = rot * tf2::Vector3(0, 0, 1);   // optical z in base_link
  const tf2::Vector3 right = rot * tf2::Vector3(1, 0, 0);  // optical x in base_link
  CameraExtrinsics e;
  e.x_m = p.x;
  e.y_m = p.y;
  e.z_m = p.z;
  e.pitch_down_rad = std::asin(std::clamp(-axis.z(), -1.0, 1.0));
  e.yaw_rad = std::atan2(axis.y(), axis.x());
  // Rolled about the optical axis: the image's x axis leaves the horizontal plane (its z and
  // the image y axis's z are -sin(roll) cos(pitch) and -cos(roll) cos(pitch)).
  const tf2::Vector3 down = rot * tf2::Vector3(0, 1, 0);
  const double roll = std::atan2(-right.z(), -down.z());
  if (std::fabs(roll) > kMaxCameraRollRad) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "camera mount is rolled %.1f deg about the optical axis (rb5 models pitch and "
                  "yaw only, at most %.1f deg roll)",
                  rad_to_deg(roll), rad_to_deg(kMaxCameraRollRad));
    out.error = text;
    return out;
  }
  out.extrinsics = e;
  return out;
}

geometry_msgs::Transform transform_from_extrinsics(const CameraExtrinsics& e) {
  tf2::Matrix3x3 yaw_pitch;
  yaw_pitch.setRPY(0.0, e.pitch_down_rad, e.yaw_rad);
  const tf2::Matrix3x3 rot = yaw_pitch * kBodyFromOptical;
  tf2::Quaternion q;
  rot.getRotation(q);
  geometry_msgs::Transform t;
  t.translation.x = e.x_m;
  t.translation.y = e.y_m;
  t.translation.z = e.z_m;
  t.rotation = message_of(q);
  return t;
}

}  // namespace rb5::ros1
