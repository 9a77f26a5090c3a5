#include "ros/point_cloud_conversion.hpp"

#include <cmath>
#include <cstring>
#include <optional>

namespace rb5::ros1 {
namespace {

CloudConversion fail(const sensor_msgs::PointCloud2& cloud, const std::string& what) {
  CloudConversion out;
  out.error = "point cloud (frame_id '" + cloud.header.frame_id + "', stamp " +
              std::to_string(cloud.header.stamp.toSec()) + "): " + what;
  return out;
}

std::optional<std::uint32_t> float_field_offset(const sensor_msgs::PointCloud2& cloud,
                                                const std::string& name, std::string& error) {
  for (const auto& f : cloud.fields) {
    if (f.name != name) continue;
    if (f.datatype != sensor_msgs::PointField::FLOAT32 || f.count != 1) {
      error = "field '" + name + "' is not one FLOAT32 (datatype " + std::to_string(f.datatype) +
              ", count " + std::to_string(f.count) + ")";
      return std::nullopt;
    }
    if (f.offset + 4u > cloud.point_step) {
      error = "field '" + name + "' at offset " + std::to_string(f.offset) +
              " does not fit in point_step " + std::to_string(cloud.point_step);
      return std::nullopt;
    }
    return f.offset;
  }
  error = "no field '" + name + "'";
  return std::nullopt;
}

}  // namespace

CloudConversion convert_point_cloud(const sensor_msgs::PointCloud2& cloud) {
  if (cloud.is_bigendian) return fail(cloud, "big-endian clouds are not supported");
  std::string error;
  const auto ox = float_field_offset(cloud, "x", error);
  const auto oy = ox ? float_field_offset(cloud, "y", error) : std::nullopt;
  const auto oz = oy ? float_field_offset(cloud, "z", error) : std::nullopt;
  if (!oz) return fail(cloud, error);
  const std::size_t count = std::size_t{cloud.width} * cloud.height;
  if (count == 0) return fail(cloud, "empty cloud (0 points)");
  if (count > kMaxCloudPoints) {
    return fail(cloud, std::to_string(count) + " points, above " + std::to_string(kMaxCloudPoints));
  }
  if (cloud.row_step < std::size_t{cloud.width} * cloud.point_step) {
    return fail(cloud,
                "row_step " + std::to_string(cloud.row_step) + " is below width x point_step");
  }
  if (cloud.data.size() != std::size_t{cloud.row_step} * cloud.height) {
    return fail(cloud, "data holds " + std::to_string(cloud.data.size()) +
                           " bytes, row_step x height is " +
                           std::to_string(std::size_t{cloud.row_step} * cloud.height));
  }
  if (cloud.header.stamp.isZero()) return fail(cloud, "stamp is zero");

  CloudConversion out;
  robot::SensorFrame frame;
  frame.is_cloud = true;
  frame.stamp_s = cloud.header.stamp.toSec();
  frame.xyz.reserve(3 * count);
  for (std::size_t r = 0; r < cloud.height; ++r) {
    const std::uint8_t* row = cloud.data.data() + r * cloud.row_step;
    for (std::size_t i = 0; i < cloud.width; ++i) {
      const std::uint8_t* p = row + i * cloud.point_step;
      float xyz[3];
      std::memcpy(&xyz[0], p + *ox, 4);
      std::memcpy(&xyz[1], p + *oy, 4);
      std::memcpy(&xyz[2], p + *oz, 4);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        ++out.dropped_non_finite;
        continue;
      }
      frame.xyz.insert(frame.xyz.end(), xyz, xyz + 3);
    }
  }
  if (frame.xyz.empty()) {
    CloudConversion bad =
        fail(cloud, "no finite point (all " + std::to_string(count) + " NaN/inf)");
    bad.dropped_non_finite = out.dropped_non_finite;
    return bad;
  }
  out.frame = std::move(frame);
  return out;
}

}  // namespace rb5::ros1
