// sensor_msgs/PointCloud2 (the RealSense driver's /camera/depth/color/points) -> the robot's
// SensorFrame (xyz in the camera optical frame). The x, y, z fields must be FLOAT32; sizes,
// offsets and the data length are checked against each other. Non-finite points (organized clouds
// mark missing returns with NaN) are dropped and counted; a cloud with no finite point is an error.
#pragma once
#include <sensor_msgs/PointCloud2.h>

#include <cstddef>
#include <string>

#include "ros/depth_image_conversion.hpp"

namespace rb5::ros1 {

/// The largest cloud accepted [points] (the D435 gives at most 1280 x 720).
inline constexpr std::size_t kMaxCloudPoints = 4096u * 4096u;

struct CloudConversion : FrameConversion {
  std::size_t dropped_non_finite = 0;
};

CloudConversion convert_point_cloud(const sensor_msgs::PointCloud2& cloud);

}  // namespace rb5::ros1
