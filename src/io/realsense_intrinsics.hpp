// The depth-stream intrinsics of a RealSense recording, as the `intrinsics.json` beside the
// shared D435 frames gives them ({"depth": {"width", "height", "fx", "fy", "cx", "cy",
// "distortion_model", "D", "depth_unit_m"}}).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "common/robot_config.hpp"

namespace rb5::io {

struct DepthStreamInfo {
  CameraIntrinsics intrinsics;
  double depth_unit_m = 0.001;  ///< metres per uint16 depth unit
};

/// Parses the JSON text. Throws std::runtime_error "<source_name>: <problem>" for malformed
/// JSON, a missing or mistyped key (named with its path, e.g. "depth.fx"), out-of-range values,
/// or non-zero distortion coefficients (rb5 assumes an undistorted pinhole depth stream).
DepthStreamInfo parse_realsense_intrinsics(std::string_view json_text,
                                           const std::string& source_name);

DepthStreamInfo load_realsense_intrinsics(const std::filesystem::path& path);

}  // namespace rb5::io
