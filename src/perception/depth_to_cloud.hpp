// Deprojection of a depth image into an organized xyz cloud in the camera optical frame
// (z forward, x right, y down) [m], as librealsense's rs2_deproject_pixel_to_point does for an
// undistorted pinhole stream. Invalid pixels (depth 0) become NaN points.
#pragma once

#include <vector>

#include "perception/sensor_frame.hpp"

namespace rb5 {

/// Fills `xyz` (resized to 3 * width * height; reuse it to avoid allocations) and returns a
/// view of it. Throws std::invalid_argument for the same malformed views Perception rejects.
PointCloudView depth_to_cloud(const DepthImageView& depth, std::vector<float>& xyz);

}  // namespace rb5
