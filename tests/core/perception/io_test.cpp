// The sensor-data loaders: depth PNG (libpng), RealSense intrinsics JSON, PCD (ascii, binary,
// binary_compressed/LZF), on real files and on corrupt ones built in memory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <lzf.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/depth_png.hpp"
#include "io/file_bytes.hpp"
#include "io/pcd.hpp"
#include "io/realsense_intrinsics.hpp"

namespace rb5::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kClouds = fs::path(RB5_SHARED_DATA_DIR) / "clouds";

template <typename F>
void expect_error(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one saying \"" << text << "\"";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

// A PNG in memory through libpng's simplified writer (format: PNG_FORMAT_GRAY, _LINEAR_Y, ...).
std::vector<std::uint8_t> encode_png(std::uint32_t format, int width, int height,
                                     const void* pixels) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.format = format;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_get_memory_size(image, size, 0, pixels, 0, nullptr));
  std::vector<std::uint8_t> out(size);
  EXPECT_TRUE(png_image_write_to_memory(&image, out.data(), &size, 0, pixels, 0, nullptr));
  out.resize(size);
  return out;
}

TEST(DepthPng, DecodesSixteenBitValuesExactly) {
  std::vector<std::uint16_t> pixels(7 * 5);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    pixels[i] = static_cast<std::uint16_t>(i * 1871 + 3);  // both bytes differ: catches byte order
  }
  const auto png = encode_png(PNG_FORMAT_LINEAR_Y, 7, 5, pixels.data());
  const DepthImage image = decode_depth_png(png, "mem.png");
  EXPECT_EQ(image.width_px, 7);
  EXPECT_EQ(image.height_px, 5);
  EXPECT_EQ(image.depth, pixels);
}

TEST(DepthPng, RejectsWrongBitDepthAndColour) {
  const std::vector<std::uint8_t> grey8(16 * 4, 100);
  expect_error(
      [&] { decode_depth_png(encode_png(PNG_FORMAT_GRAY, 16, 4, grey8.data()), "g8.png"); },
      "g8.png: not a depth image: 8-bit greyscale, expected 16-bit greyscale");
  const std::vector<std::uint8_t> rgb8(16 * 4 * 3, 100);
  expect_error([&] { decode_depth_png(encode_png(PNG_FORMAT_RGB, 16, 4, rgb8.data()), "c.png"); },
               "8-bit RGB");
}

TEST(DepthPng, RejectsCorruptData) {
  std::vector<std::uint16_t> pixels(64 * 64);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint16_t>(i * 7);
  const auto png = encode_png(PNG_FORMAT_LINEAR_Y, 64, 64, pixels.data());
  expect_error([&] { decode_depth_png(bytes_of("not a png at all"), "x.png"); },
               "x.png: not a PNG file (bad signature)");
  expect_error([&] { decode_depth_png({}, "empty.png"); }, "bad signature");
  for (const std::size_t keep :
       {std::size_t{12}, std::size_t{40}, png.size() / 2, png.size() - 13}) {
    const std::vector<std::uint8_t> cut(png.begin(),
                                        png.begin() + static_cast<std::ptrdiff_t>(keep));
    expect_error([&] { decode_depth_png(cut, "cut.png"); }, "cut.png: ");
  }
  // A flipped byte inside the image data fails a CRC or the inflate stream.
  std::vector<std::uint8_t> flipped = png;
  flipped[flipped.size() / 2] ^= 0x5a;
  expect_error([&] { decode_depth_png(flipped, "flip.png"); }, "flip.png: ");
  const std::vector<std::uint16_t> wide(5000, 1000);
  expect_error(
      [&] { decode_depth_png(encode_png(PNG_FORMAT_LINEAR_Y, 5000, 1, wide.data()), "w.png"); },
      "w.png: image size 5000 x 1 is not in [1, 4096]");
  expect_error([&] { load_depth_png("/nonexistent/depth.png"); },
               "/nonexistent/depth.png: cannot open");
}

TEST(DepthPng, RealSenseFrameMatchesItsRecordedStatistics) {
  const fs::path file = kClouds / "realsense_d435_office_wall" / "depth_0.png";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  const DepthImage image = load_depth_png(file);
  ASSERT_EQ(image.width_px, 640);
  ASSERT_EQ(image.height_px, 480);
  // intrinsics.json, decoded independently from the ROS bag: centre pixel 1536 mm, 93.268 %
  // valid, min 341, max 3182, median of the valid pixels 1471.
  EXPECT_EQ(image.depth[240 * 640 + 320], 1536);
  std::vector<std::uint16_t> valid;
  for (const std::uint16_t d : image.depth) {
    if (d != 0) valid.push_back(d);
  }
  EXPECT_NEAR(static_cast<double>(valid.size()) / image.depth.size(), 0.9326822916666667, 1e-9);
  EXPECT_EQ(*std::min_element(valid.begin(), valid.end()), 341);
  EXPECT_EQ(*std::max_element(valid.begin(), valid.end()), 3182);
  std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2),
                   valid.end());
  EXPECT_EQ(valid[valid.size() / 2], 1471);
}

TEST(DepthPng, TumFrameLoads) {
  const fs::path file = kClouds / "tum_rgbd_sample" / "TUM_depth.png";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  const DepthImage image = load_depth_png(file);
  ASSERT_EQ(image.width_px, 640);
  ASSERT_EQ(image.height_px, 480);
  std::vector<std::uint16_t> valid;
  for (const std::uint16_t d : image.depth) {
    if (d != 0) valid.push_back(d);
  }
  ASSERT_GT(valid.size(), image.depth.size() / 2);
  std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2),
                   valid.end());
  const double median_m = valid[valid.size() / 2] / 5000.0;  // TUM: 5000 units per metre
  EXPECT_GT(median_m, 1.0);
  EXPECT_LT(median_m, 4.0);
}

TEST(RealSenseIntrinsics, ReadsTheSharedFile) {
  const fs::path file = kClouds / "realsense_d435_office_wall" / "intrinsics.json";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  const DepthStreamInfo info = load_realsense_intrinsics(file);
  EXPECT_EQ(info.intrinsics.width_px, 640);
  EXPECT_EQ(info.intrinsics.height_px, 480);
  EXPECT_DOUBLE_EQ(info.intrinsics.fx_px, 390.43145751953125);
  EXPECT_DOUBLE_EQ(info.intrinsics.fy_px, 390.43145751953125);
  EXPECT_DOUBLE_EQ(info.intrinsics.cx_px, 331.38787841796875);
  EXPECT_DOUBLE_EQ(info.intrinsics.cy_px, 242.18734741210938);
  EXPECT_NEAR(info.depth_unit_m, 0.001, 1e-9);
}

TEST(RealSenseIntrinsics, RejectsBadFiles) {
  const std::string good =
      R"({"depth": {"width": 640, "height": 480, "fx": 390.4, "fy": 390.4, "cx": 331.4,
          "cy": 242.2, "D": [0, 0, 0, 0, 0], "depth_unit_m": 0.001}})";
  EXPECT_NO_THROW(parse_realsense_intrinsics(good, "good.json"));
  expect_error([] { parse_realsense_intrinsics("{\"depth\": {", "a.json"); },
               "a.json: malformed JSON");
  expect_error([] { parse_realsense_intrinsics("[1, 2]", "b.json"); }, "missing object \"depth\"");
  std::string s = good;
  s.replace(s.find("\"fx\""), 4, "\"fz\"");
  expect_error([&] { parse_realsense_intrinsics(s, "c.json"); }, "c.json: missing key depth.fx");
  s = good;
  s.replace(s.find("390.4"), 5, "\"390\"");
  expect_error([&] { parse_realsense_intrinsics(s, "d.json"); }, "depth.fx is not a number");
  s = good;
  s.replace(s.find("[0, 0"), 5, "[0.1, 0");
  expect_error([&] { parse_realsense_intrinsics(s, "e.json"); }, "non-zero distortion");
  s = good;
  s.replace(s.find("640"), 3, "-64");
  expect_error([&] { parse_realsense_intrinsics(s, "f.json"); }, "depth.width/height");
  s = good;
  s.replace(s.find("0.001"), 5, "0.000");
  expect_error([&] { parse_realsense_intrinsics(s, "g.json"); }, "depth_unit_m");
}

// A small PCD header; `data` is DATA's value.
std::string pcd_header(const std::string& fields, const std::string& size, const std::string& type,
                       std::size_t width, std::size_t height, const std::string& data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " +
         size + "\nTYPE " + type + "\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(width) + "\nHEIGHT " +
         std::to_string(height) + "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(width * height) + "\nDATA " + data + "\n";
}

// Four points with an extra field (intensity) between y and z, one NaN point.
const float kPoints[4][4] = {{1.0f, 2.0f, 9.0f, 3.0f},
                             {-0.5f, 0.25f, 1.0f, 4.5f},
                             {NAN, NAN, 0.0f, NAN},
                             {7.f, 8.f, 2.f, 9.f}};

void expect_points(const PointCloudXyz& c) {
  ASSERT_EQ(c.size(), 4U);
  EXPECT_EQ(c.width, 2U);
  EXPECT_EQ(c.height, 2U);
  for (std::size_t i = 0; i < 4; ++i) {
    const float want[3] = {kPoints[i][0], kPoints[i][1], kPoints[i][3]};
    for (std::size_t a = 0; a < 3; ++a) {
      if (std::isnan(want[a])) {
        EXPECT_TRUE(std::isnan(c.xyz[3 * i + a]));
      } else {
        EXPECT_EQ(c.xyz[3 * i + a], want[a]) << "point " << i << " axis " << a;
      }
    }
  }
}

TEST(Pcd, ReadsAsciiBinaryAndCompressed) {
  const std::string fields = "x y intensity z", size = "4 4 4 4", type = "F F F F";
  std::string ascii = pcd_header(fields, size, type, 2, 2, "ascii");
  ascii += "1 2 9 3\n-0.5 0.25 1 4.5\r\nnan nan 0 nan\n\n7 8 2 9";
  expect_points(parse_pcd(bytes_of(ascii), "a.pcd"));

  std::string binary = pcd_header(fields, size, type, 2, 2, "binary");
  std::vector<std::uint8_t> bin = bytes_of(binary);
  const auto* raw = reinterpret_cast<const std::uint8_t*>(kPoints);
  bin.insert(bin.end(), raw, raw + sizeof kPoints);
  expect_points(parse_pcd(bin, "b.pcd"));

  // binary_compressed: the fields one after another (all x, all y, ...), LZF-compressed.
  std::vector<std::uint8_t> soa(sizeof kPoints);
  for (std::size_t f = 0; f < 4; ++f) {
    for (std::size_t i = 0; i < 4; ++i) std::memcpy(&soa[(f * 4 + i) * 4], &kPoints[i][f], 4);
  }
  std::vector<std::uint8_t> packed(soa.size() * 2 + 16);
  const unsigned n = lzf_compress(soa.data(), static_cast<unsigned>(soa.size()), packed.data(),
                                  static_cast<unsigned>(packed.size()));
  ASSERT_GT(n, 0U);
  std::vector<std::uint8_t> comp =
      bytes_of(pcd_header(fields, size, type, 2, 2, "binary_compressed"));
  const std::uint32_t sizes[2] = {n, static_cast<std::uint32_t>(soa.size())};
  const auto* sz = reinterpret_cast<const std::uint8_t*>(sizes);
  comp.insert(comp.end(), sz, sz + 8);
  comp.insert(comp.end(), packed.begin(), packed.begin() + n);
  expect_points(parse_pcd(comp, "c.pcd"));

  // Corrupt compressed stream: sizes that lie, and a truncated stream.
  std::vector<std::uint8_t> lie = comp;
  const std::size_t at = lie.size() - n - 4;  // the uncompressed size
  lie[at] = static_cast<std::uint8_t>(lie[at] + 4);
  expect_error([&] { parse_pcd(lie, "lie.pcd"); }, "uncompressed bytes, expected 64");
  std::vector<std::uint8_t> cut(comp.begin(), comp.end() - 3);
  expect_error([&] { parse_pcd(cut, "cut.pcd"); }, "cut.pcd: binary_compressed data says");
  std::vector<std::uint8_t> short_stream = comp;
  std::uint32_t fewer = n - 3;
  std::memcpy(&short_stream[short_stream.size() - n - 8], &fewer, 4);
  expect_error([&] { parse_pcd(short_stream, "s.pcd"); }, "is corrupt (LZF");
  // A header claiming a huge cloud over a few compressed bytes is refused before allocating.
  std::vector<std::uint8_t> huge =
      bytes_of(pcd_header(fields, size, type, 10000, 1000, "binary_compressed"));
  const std::uint32_t huge_sizes[2] = {4, 10000U * 1000U * 16U};
  const auto* hs = reinterpret_cast<const std::uint8_t*>(huge_sizes);
  huge.insert(huge.end(), hs, hs + 8);
  huge.insert(huge.end(), {0, 0, 0, 0});
  expect_error([&] { parse_pcd(huge, "huge.pcd"); }, "not plausible for LZF");
}

TEST(Pcd, RejectsBadHeadersAndTruncatedData) {
  const std::string xyz = "x y z", s3 = "4 4 4", f3 = "F F F";
  auto err = [](const std::string& text, const std::string& want) {
    expect_error([&] { parse_pcd(bytes_of(text), "bad.pcd"); }, want);
  };
  err("", "header ends before a DATA line");
  err("VERSION 0.7\nFIELDS x y z\n", "header ends before a DATA line");
  err(std::string(100, '\n'), "no DATA line in the first 64 header lines");
  err("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
      "SIZE has 2 entries for 3 FIELDS");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nDATA ascii\n1 2 3\n",
      "type \"Q\" is not F, I or U");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nDATA ascii\n1 2 3\n", "no WIDTH");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH abc\nDATA ascii\n",
      "\"abc\" is not a non-negative integer");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 3\nDATA ascii\n",
      "POINTS 3 is not WIDTH x HEIGHT = 2");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA zip\n", "unknown data format \"zip\"");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nCOLOUR 1\nDATA ascii\n",
      "unknown header key");
  err("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nDATA ascii\n1 2\n", "FIELDS has no x, y and z");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F U\nWIDTH 1\nDATA ascii\n1 2 3\n",
      "field z must be one float32");
  err("FIELDS x y z\nSIZE 4 4 8\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
      "field z must be one float32");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 999999999\nHEIGHT 999999999\nDATA binary\n",
      "WIDTH x HEIGHT is more than");
  // The shortest possible ascii data (one character per value, no final newline) is accepted.
  EXPECT_EQ(parse_pcd(bytes_of("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nDATA ascii\n"
                               "1 2 3\n4 5 6\n7 8 9"),
                      "ok.pcd")
                .size(),
            3U);
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nDATA ascii\n1.5 2.5 3.5\n4.5 5.5 6.5\n",
      "ascii data ends at point 2 of 3");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nDATA ascii\n1 2 3\n",
      "too short for 100000000 points");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n10 20\n",
      "ascii point 0 has 2 values, expected 3");
  err("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 x3\n",
      "\"x3\" is not a number");
  std::string b = pcd_header(xyz + " w", s3 + " 4", f3 + " F", 2, 1, "binary");
  err(b + std::string(20, '\0'),
      "binary data is 20 bytes, expected 32 (2 points of 16 bytes): truncated");
  err(pcd_header(xyz + " w", s3 + " 4", f3 + " F", 2, 1, "binary_compressed") + "abc",
      "truncated before its sizes");
  expect_error([] { load_pcd("/nonexistent/cloud.pcd"); }, "/nonexistent/cloud.pcd: cannot open");
}

TEST(Pcd, ReadsTheSharedKinectClouds) {
  const fs::path office = kClouds / "pcl_office1" / "office1.pcd";
  if (!fs::exists(office)) GTEST_SKIP() << "shared data not found: " << office;
  for (const fs::path& file :
       {office, kClouds / "pcl_openni_grabber_frames" / "pcd_frame_20121214T142255.814212.pcd"}) {
    SCOPED_TRACE(file.string());
    const PointCloudXyz c = load_pcd(file);
    ASSERT_EQ(c.width, 640U);
    ASSERT_EQ(c.height, 480U);
    ASSERT_EQ(c.size(), 640U * 480U);
    std::size_t finite = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const float* p = &c.xyz[3 * i];
      if (!std::isfinite(p[2])) continue;
      ++finite;
      EXPECT_GT(p[2], 0.3f);  // structured light: nothing valid nearer than ~0.5 m
      EXPECT_LT(p[2], 12.0f);
    }
    EXPECT_GT(finite, c.size() * 3 / 4);
    // Organized: the centre row's y is ~0 (cy = 240) and x grows with the column.
    const float* left = &c.xyz[3 * (240 * 640 + 160)];
    const float* right = &c.xyz[3 * (240 * 640 + 480)];
    ASSERT_TRUE(std::isfinite(left[0]) && std::isfinite(right[0]));
    EXPECT_LT(left[0], right[0]);
  }
  // Truncated copy of the real compressed file.
  const std::vector<std::uint8_t> bytes = read_file_bytes(office);
  const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 100000);
  expect_error([&] { parse_pcd(cut, "office1-cut.pcd"); },
               "office1-cut.pcd: binary_compressed data says");
}

}  // namespace
}  // namespace rb5::io
