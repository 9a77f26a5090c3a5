// tf (geometry_msgs/Transform) <-> rb5's frames: a planar pose of base_link in map (REP-105: x
// forward, z up; roll and pitch dropped), and the camera mounting (base_link -> the camera
// optical frame, REP-103 optical: z forward, x right, y down) as rb5's CameraExtrinsics.
#pragma once
#include <geometry_msgs/Transform.h>

#include <optional>
#include <string>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"

namespace rb5::ros1 {

Pose2 pose_from_transform(const geometry_msgs::Transform& t);
geometry_msgs::Transform transform_from_pose(const Pose2& pose);

/// Largest roll of the camera about its optical axis rb5 accepts (it does not model roll) [rad].
inline constexpr double kMaxCameraRollRad = 0.035;  // 2 deg

struct ExtrinsicsConversion {
  std::optional<CameraExtrinsics> extrinsics;
  std::string error;
};
/// base_link -> optical frame; an error when the camera is rolled about its optical axis by more
/// than kMaxCameraRollRad or the transform is not finite.
ExtrinsicsConversion extrinsics_from_transform(const geometry_msgs::Transform& base_to_optical);
geometry_msgs::Transform transform_from_extrinsics(const CameraExtrinsics& extrinsics);

}  // namespace rb5::ros1
