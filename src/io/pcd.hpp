// PCD point-cloud files (PCL's format, v0.6/v0.7): DATA ascii, binary and binary_compressed
// (LZF, fields stored one after another). Only x, y, z are kept, as float32 triples in the
// sensor's frame (PCL's OpenNI clouds: the camera optical frame, z forward, x right, y down).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "perception/sensor_frame.hpp"

namespace rb5::io {

struct PointCloudXyz {
  std::size_t width = 0;   ///< points per row (organized clouds) or the point count
  std::size_t height = 1;  ///< rows (1 for unorganized clouds)
  std::vector<float> xyz;  ///< 3 floats per point [m]; invalid points stay NaN as in the file
  bool viewpoint_is_identity = true;  ///< VIEWPOINT 0 0 0 1 0 0 0: points are in the sensor frame

  std::size_t size() const { return xyz.size() / 3; }
  PointCloudView view() const {
    PointCloudView v;
    v.data = xyz.data();
    v.point_count = size();
    v.stride_floats = 3;
    return v;
  }
};

/// Parses a PCD held in memory. Throws std::runtime_error "<source_name>: <problem>" naming
/// the header line or data position for a bad header (missing/inconsistent FIELDS, SIZE, TYPE,
/// COUNT, WIDTH, HEIGHT, POINTS, DATA; x, y, z missing or not float32), truncated data, or
/// corrupt compressed data.
PointCloudXyz parse_pcd(std::span<const std::uint8_t> bytes, const std::string& source_name);

/// Reads and parses a PCD file (errors name the file).
PointCloudXyz load_pcd(const std::filesystem::path& path);

}  // namespace rb5::io
