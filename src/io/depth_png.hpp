// 16-bit depth PNG files (RealSense exports, TUM RGB-D): one uint16 depth unit per pixel,
// 0 = no return. The metres per unit and the intrinsics are not in the file: the caller gives
// them (0.001 for RealSense, 1/5000 for TUM).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "common/robot_config.hpp"
#include "perception/sensor_frame.hpp"

namespace rb5::io {

struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint16_t> depth;  ///< row-major, width_px * height_px, native byte order

  /// A view for Perception::update(); `intrinsics` must describe this image.
  DepthImageView view(const CameraIntrinsics& intrinsics, double depth_scale_m) const {
    DepthImageView v;
    v.data = depth.data();
    v.width_px = width_px;
    v.height_px = height_px;
    v.row_stride_px = static_cast<std::size_t>(width_px);
    v.depth_scale_m = depth_scale_m;
    v.intrinsics = intrinsics;
    return v;
  }
};

/// Decodes a 16-bit greyscale PNG (big-endian samples, per the PNG spec) held in memory.
/// Throws std::runtime_error "<source_name>: <problem>" for a bad signature, truncated data,
/// CRC errors, a size beyond 4096 x 4096 or more image data than the file can hold (deflate expands
/// at most 1032-fold), or any bit depth / colour type other than 16-bit greyscale.
DepthImage decode_depth_png(std::span<const std::uint8_t> bytes, const std::string& source_name);

/// Reads and decodes a depth PNG file (errors name the file).
DepthImage load_depth_png(const std::filesystem::path& path);

}  // namespace rb5::io
