// Depth image + camera_info -> SensorFrame: both encodings, padded rows, byte order, and every
// malformed field refused with a message naming it.
#include "ros/depth_image_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace rb5::ros1 {
namespace {

CameraIntrinsics small_camera() {
  CameraIntrinsics k;
  k.width_px = 4;
  k.height_px = 3;
  k.fx_px = 2.0;
  k.fy_px = 2.5;
  k.cx_px = 1.5;
  k.cy_px = 1.0;
  return k;
}

sensor_msgs::CameraInfo info_of(const CameraIntrinsics& k) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = "camera_depth_optical_frame";
  info.width = static_cast<std::uint32_t>(k.width_px);
  info.height = static_cast<std::uint32_t>(k.height_px);
  info.K = {k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1};
  return info;
}

// A 16UC1 image whose pixel (u, v) holds 100 * v + u, rows padded by `pad` bytes.
sensor_msgs::Image u16_image(int w, int h, int pad = 0, bool big_endian = false) {
  sensor_msgs::Image img;
  img.header.stamp = ros::Time(12.5);
  img.header.frame_id = "camera_depth_optical_frame";
  img.encoding = "16UC1";
  img.width = static_cast<std::uint32_t>(w);
  img.height = static_cast<std::uint32_t>(h);
  img.step = static_cast<std::uint32_t>(2 * w + pad);
  img.is_bigendian = big_endian ? 1 : 0;
  img.data.assign(std::size_t{img.step} * img.height, 0xEE);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::uint16_t value = static_cast<std::uint16_t>(100 * v + u);
      std::uint8_t* p = img.data.data() + v * img.step + 2 * u;
      p[big_endian ? 0 : 1] = static_cast<std::uint8_t>(value >> 8);
      p[big_endian ? 1 : 0] = static_cast<std::uint8_t>(value & 0xFF);
    }
  }
  return img;
}

TEST(DepthImageConversion, U16WithPaddedRowsKeepsEveryPixel) {
  const auto k = small_camera();
  const auto out = convert_depth_image(u16_image(4, 3, 6), info_of(k), k, 0.001);
  ASSERT_TRUE(out.frame) << out.error;
  EXPECT_FALSE(out.frame->is_cloud);
  EXPECT_DOUBLE_EQ(out.frame->stamp_s, 12.5);
  EXPECT_DOUBLE_EQ(out.frame->depth_scale_m, 0.001);
  ASSERT_EQ(out.frame->image.depth.size(), 12u);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) EXPECT_EQ(out.frame->image.depth[v * 4 + u], 100 * v + u);
  }
  const DepthImageView view = out.frame->depth_view();
  EXPECT_EQ(view.width_px, 4);
  EXPECT_DOUBLE_EQ(view.intrinsics.fy_px, 2.5);
}

TEST(DepthImageConversion, BigEndianSamplesAreSwapped) {
  const auto k = small_camera();
  const auto out = convert_depth_image(u16_image(4, 3, 0, true), info_of(k), k, 0.001);
  ASSERT_TRUE(out.frame) << out.error;
  EXPECT_EQ(out.frame->image.depth[2 * 4 + 3], 203);
}

TEST(DepthImageConversion, Float32MetresBecomeMillimetresAndInvalidBecomesZero) {
  const auto k = small_camera();
  sensor_msgs::Image img;
  img.header.stamp = ros::Time(3.0);
  img.encoding = "32FC1";
  img.width = 4;
  img.height = 3;
  img.step = 16;
  std::vector<float> m = {1.2345f,
                          0.0f,
                          -1.0f,
                          std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity(),
                          70.0f,
                          2.0f,
                          0.3f,
                          0.0004f,
                          65.535f,
                          9.9996f,
                          5.0f};
  img.data.resize(48);
  std::memcpy(img.data.data(), m.data(), 48);
  const auto out = convert_depth_image(img, info_of(k), k, 0.001);
  ASSERT_TRUE(out.frame) << out.error;
  const std::vector<std::uint16_t> expect = {1235, 0, 0, 0, 0, 0, 2000, 300, 0, 65535, 10000, 5000};
  EXPECT_EQ(out.frame->image.depth, expect);
  EXPECT_DOUBLE_EQ(out.frame->depth_scale_m, 0.001);
}

void expect_error(const sensor_msgs::Image& img, const sensor_msgs::CameraInfo& info,
                  const std::string& needle) {
  const auto out = convert_depth_image(img, info, small_camera(), 0.001);
  EXPECT_FALSE(out.frame);
  EXPECT_NE(out.error.find(needle), std::string::npos) << out.error;
  EXPECT_NE(out.error.find("depth image"), std::string::npos) << out.error;
}

TEST(DepthImageConversion, BadMessagesAreRefusedNamingTheField) {
  const auto k = small_camera();
  auto img = u16_image(4, 3);
  img.encoding = "rgb8";
  expect_error(img, info_of(k), "encoding 'rgb8'");

  img = u16_image(4, 3);
  img.width = 0;
  img.data.clear();
  expect_error(img, info_of(k), "empty image");

  img = u16_image(4, 3);
  img.data.pop_back();
  expect_error(img, info_of(k), "data holds 23 bytes");

  img = u16_image(4, 3);
  img.step = 6;
  expect_error(img, info_of(k), "step 6");

  img = u16_image(4, 3);
  img.header.stamp = ros::Time(0);
  expect_error(img, info_of(k), "stamp is zero");

  auto other = k;
  other.width_px = 8;
  expect_error(u16_image(4, 3), info_of(other), "camera_info is 8x3");

  other = k;
  other.fx_px = 3.0;
  expect_error(u16_image(4, 3), info_of(other), "differs from the camera the node started with");

  auto info = info_of(k);
  info.K[0] = std::numeric_limits<double>::quiet_NaN();
  expect_error(u16_image(4, 3), info, "K is not finite");
  info = info_of(k);
  info.K[4] = -1.0;
  expect_error(u16_image(4, 3), info, "must be positive");
}

TEST(DepthImageConversion, IntrinsicsFromCameraInfo) {
  const auto k = small_camera();
  const auto out = intrinsics_from_camera_info(info_of(k));
  ASSERT_TRUE(out.intrinsics) << out.error;
  EXPECT_TRUE(same_intrinsics(*out.intrinsics, k));
  sensor_msgs::CameraInfo zero;
  EXPECT_FALSE(intrinsics_from_camera_info(zero).intrinsics);
}

}  // namespace
}  // namespace rb5::ros1
