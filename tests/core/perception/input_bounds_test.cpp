// Inputs bounded before they are trusted (issue 9): every file reader of the core refuses what is
// not a regular file (a FIFO would hang it), a depth PNG's claimed size is checked against the
// file's size before anything is allocated, and a camera configuration beyond the depth image
// limit is refused by the one configuration validation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "io/depth_png.hpp"
#include "io/file_bytes.hpp"
#include "io/pcd.hpp"
#include "io/realsense_intrinsics.hpp"

namespace rb5::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A temporary folder for this test, removed at the end.
class Folder {
 public:
  Folder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("rb5_inputs_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string fifo(const std::string& name) const {
    const std::string p = (path_ / name).string();
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0);
    return p;
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// A FIFO with no writer: opening it for reading blocks forever unless the reader refuses it. A
// regression hangs here (the ctest timeout catches it).
TEST(InputBounds, EveryCoreFileReaderRefusesAFifo) {
  const Folder dir;
  const std::string fifo = dir.fifo("input");
  EXPECT_THAT(error_of([&] { read_file_bytes(fifo); }), HasSubstr(fifo + ": is a FIFO"));
  EXPECT_THAT(error_of([&] { load_depth_png(fifo); }), HasSubstr("is a FIFO, not a regular file"));
  EXPECT_THAT(error_of([&] { load_pcd(fifo); }), HasSubstr("is a FIFO, not a regular file"));
  EXPECT_THAT(error_of([&] { load_realsense_intrinsics(fifo); }),
              HasSubstr("is a FIFO, not a regular file"));
  EXPECT_THAT(error_of([&] { load_config_yaml(fifo); }), HasSubstr("is a FIFO"));
  // A folder is refused the same way (an ifstream would read it as empty or fail oddly).
  EXPECT_THAT(error_of([&] { load_config_yaml(dir.path("")); }), HasSubstr("is a directory"));
  EXPECT_THAT(error_of([&] { read_file_bytes("/dev/zero"); }), HasSubstr("is a character device"));
  // A regular file still reads.
  std::ofstream(dir.path("c.yaml")) << "robot: {max_speed_mps: 0.4}\n";
  EXPECT_DOUBLE_EQ(load_config_yaml(dir.path("c.yaml")).robot.max_speed_mps, 0.4);
}

// A small valid 16-bit greyscale PNG whose IHDR is then rewritten to claim width x height (with
// a correct CRC, so only the size check can refuse it).
std::vector<std::uint8_t> png_claiming(std::uint32_t width, std::uint32_t height) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.format = PNG_FORMAT_LINEAR_Y;
  image.width = 4;
  image.height = 4;
  const std::vector<std::uint16_t> pixels(16, 1000);
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_get_memory_size(image, size, 0, pixels.data(), 0, nullptr));
  std::vector<std::uint8_t> out(size);
  EXPECT_TRUE(png_image_write_to_memory(&image, out.data(), &size, 0, pixels.data(), 0, nullptr));
  out.resize(size);
  // Signature (8), IHDR length (4), "IHDR" (4), width (4), height (4), ... CRC after 13 bytes.
  const auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out[at + k] = static_cast<std::uint8_t>(v >> (24 - 8 * k));
  };
  put32(16, width);
  put32(20, height);
  put32(29, static_cast<std::uint32_t>(crc32(0, out.data() + 12, 17)));
  return out;
}

TEST(InputBounds, DepthPngClaimingMoreThanItsBytesCanHoldIsRefusedBeforeAllocating) {
  const std::vector<std::uint8_t> honest = png_claiming(4, 4);
  EXPECT_EQ(decode_depth_png(honest, "ok.png").width_px, 4);
  // 4096 x 4096 x 2 bytes (32 MB) from a file of ~100 bytes: deflate cannot expand that much.
  const std::string err = error_of([&] { decode_depth_png(png_claiming(4096, 4096), "big.png"); });
  EXPECT_THAT(err, HasSubstr("big.png: image size 4096 x 4096 needs 33558528 bytes"));
  EXPECT_THAT(err, HasSubstr("truncated or corrupt header"));
  // Beyond the side limit, the limit is named.
  EXPECT_THAT(error_of([&] { decode_depth_png(png_claiming(100000, 100000), "huge.png"); }),
              HasSubstr("not in [1, 4096]"));
}

TEST(InputBounds, PcdClaimingMorePointsThanItsBytesIsRefused) {
  const std::string header =
      "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 50000000\n"
      "HEIGHT 1\nPOINTS 50000000\nDATA binary\n";
  std::vector<std::uint8_t> bytes(header.begin(), header.end());
  bytes.resize(bytes.size() + 24, 0);  // two points of the claimed 50 million
  EXPECT_THAT(error_of([&] { parse_pcd(bytes, "big.pcd"); }), HasSubstr("truncated"));
}

TEST(InputBounds, CameraBeyondTheDepthImageLimitIsAConfigError) {
  for (const char* key : {"width_px", "height_px"}) {
    const std::string yaml = std::string("camera: {intrinsics: {") + key + ": 10000}}";
    try {
      load_config_yaml_string(yaml);
      ADD_FAILURE() << yaml << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), std::string("camera.intrinsics.") + key);
      EXPECT_THAT(e.what(), HasSubstr("must be in [1, 4096]"));
    }
  }
  EXPECT_NO_THROW(load_config_yaml_string("camera: {intrinsics: {width_px: 4096}}"));
}

}  // namespace
}  // namespace rb5::io
