// sensor_msgs/Image + CameraInfo (the RealSense driver's depth stream) -> the robot's SensorFrame.
// Every field a driver (or a corrupt bag) can get wrong is checked, and a bad message gives an
// error naming the field instead of a frame: the node logs it and does not plan on it.
// Encodings: 16UC1 / mono16 (depth units, `depth_unit_m` each: 1 mm on the D435) and 32FC1
// (metres; NaN, inf and <= 0 are invalid; converted to `depth_unit_m` units). Big-endian data is
// swapped.
#pragma once
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <optional>
#include <string>

#include "common/robot_config.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::ros1 {

/// Either a frame or an error (never both).
struct FrameConversion {
  std::optional<robot::SensorFrame> frame;
  std::string error;
};

/// Pinhole intrinsics from a CameraInfo (K; the D435 depth stream has zero distortion, D is not
/// applied), or an error naming the bad field.
struct IntrinsicsConversion {
  std::optional<CameraIntrinsics> intrinsics;
  std::string error;
};
IntrinsicsConversion intrinsics_from_camera_info(const sensor_msgs::CameraInfo& info);

/// True when `a` and `b` describe the same camera (size equal, K within 1e-6 relative).
bool same_intrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b);

/// `expected`: the intrinsics the explorer was started with (Perception refuses others); a
/// camera_info that differs is an error. `depth_unit_m`: metres per 16-bit unit (0.0001 .. 0.01).
FrameConversion convert_depth_image(const sensor_msgs::Image& image,
                                    const sensor_msgs::CameraInfo& info,
                                    const CameraIntrinsics& expected, double depth_unit_m);

}  // namespace rb5::ros1
