// PointCloud2 -> SensorFrame: layout with padding, NaN points dropped, malformed clouds refused.
#include "ros/point_cloud_conversion.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace rb5::ros1 {
namespace {

// xyz + a 4-byte pad (as PCL's PointXYZ), points (i, 2i, 3i); point `nan_index` is NaN.
sensor_msgs::PointCloud2 cloud(std::size_t n, long nan_index = -1) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = ros::Time(7.0);
  c.header.frame_id = "camera_depth_optical_frame";
  sensor_msgs::PointCloud2Modifier mod(c);
  mod.setPointCloud2Fields(3, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1,
                           sensor_msgs::PointField::FLOAT32, "z", 1,
                           sensor_msgs::PointField::FLOAT32);
  c.point_step = 16;  // padded
  mod.resize(n);
  c.row_step = c.point_step * c.width;
  c.data.resize(std::size_t{c.row_step} * c.height);
  sensor_msgs::PointCloud2Iterator<float> x(c, "x"), y(c, "y"), z(c, "z");
  for (std::size_t i = 0; i < n; ++i, ++x, ++y, ++z) {
    const float f = static_cast<float>(i);
    *x = f;
    *y = 2 * f;
    *z = static_cast<long>(i) == nan_index ? std::numeric_limits<float>::quiet_NaN() : 3 * f;
  }
  return c;
}

TEST(PointCloudConversion, PaddedPointsAreReadAndNaNDropped) {
  const auto out = convert_point_cloud(cloud(5, 2));
  ASSERT_TRUE(out.frame) << out.error;
  EXPECT_TRUE(out.frame->is_cloud);
  EXPECT_EQ(out.dropped_non_finite, 1u);
  const std::vector<float> expect = {0, 0, 0, 1, 2, 3, 3, 6, 9, 4, 8, 12};
  EXPECT_EQ(out.frame->xyz, expect);
  EXPECT_EQ(out.frame->cloud_view().point_count, 4u);
}

void expect_error(const sensor_msgs::PointCloud2& c, const std::string& needle) {
  const auto out = convert_point_cloud(c);
  EXPECT_FALSE(out.frame);
  EXPECT_NE(out.error.find(needle), std::string::npos) << out.error;
}

TEST(PointCloudConversion, BadCloudsAreRefusedNamingTheProblem) {
  expect_error(cloud(1, 0), "no finite point");
  expect_error(cloud(0), "empty cloud");
  auto c = cloud(3);
  c.data.resize(c.data.size() - 1);
  expect_error(c, "data holds 47 bytes");
  c = cloud(3);
  c.fields[2].datatype = sensor_msgs::PointField::FLOAT64;
  expect_error(c, "field 'z' is not one FLOAT32");
  c = cloud(3);
  c.fields[1].name = "intensity";
  expect_error(c, "no field 'y'");
  c = cloud(3);
  c.fields[0].offset = 14;
  expect_error(c, "does not fit in point_step");
  c = cloud(3);
  c.row_step = 8;
  expect_error(c, "row_step 8");
  c = cloud(3);
  c.header.stamp = ros::Time(0);
  expect_error(c, "stamp is zero");
}

}  // namespace
}  // namespace rb5::ros1
