// Perception's inputs: non-owning views of one camera frame, exactly as a D435 (or a simulator)
// delivers them. Nothing is copied; the caller keeps the buffer alive during processing.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/robot_config.hpp"

namespace rb5 {

/// A depth image: row-major uint16 depth units, 0 = invalid (no return, or closer than the
/// sensor's minimum range). depth [m] = value * depth_scale_m.
struct DepthImageView {
  const std::uint16_t* data = nullptr;
  int width_px = 0;
  int height_px = 0;
  std::size_t row_stride_px = 0;  ///< pixels between row starts (>= width_px); 0 means width_px
  double depth_scale_m = 0.001;
  CameraIntrinsics intrinsics;
};

/// An xyz point cloud in the camera optical frame (z forward, x right, y down) [m], as
/// interleaved floats: point i is (data[i*stride], data[i*stride+1], data[i*stride+2]).
/// Invalid points are NaN, inf or all-zero (librealsense and PCL conventions).
struct PointCloudView {
  const float* data = nullptr;
  std::size_t point_count = 0;
  std::size_t stride_floats = 3;  ///< floats between consecutive points (3 for xyz, 4 for xyz+pad)
};

}  // namespace rb5
