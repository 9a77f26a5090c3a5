// The loader against map_server's own test suites: ROS 1 map_server/test (utest.cpp, rtest.cpp,
// test_constants.cpp) and nav2_map_server/test (test_constants.cpp, unit/test_map_io.cpp), with
// their test maps (tests/sim/data/map_server_peers/, see its README for where each came from),
// plus the PNG variants where libpng's simplified API changed values (gamma, grey+alpha, tRNS).
#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "sim/map_server_map.hpp"
#include "sim/world.hpp"
#include "sim/world_loader.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using testing::TempDir;

std::string peer(const std::string& name) {
  return std::string(RB5_SOURCE_DIR) + "/tests/sim/data/map_server_peers/" + name;
}

// map_server::loadMapFromFile(resp, file, res, negate, occ_th, free_th, origin, mode).
OccupancyGrid load_image(const std::string& file, double occupied, double free_th,
                         MapMode mode = MapMode::kTrinary, bool negate = false) {
  MapServerMetadata meta;
  meta.image_path = file;
  meta.resolution_m = 0.1;
  meta.occupied_thresh = occupied;
  meta.free_thresh = free_th;
  meta.mode = mode;
  meta.negate = negate;
  return occupancy_from_image(read_map_image(file), meta);
}

// test_constants.cpp (identical in both suites): lower-left pixel first.
const std::vector<std::int8_t> kValidImageContent = {
    0,   0,   0,   0,   0, 0, 0,   0,   0,   0, 100, 100, 100, 100, 0, 0, 100, 100, 100, 0,
    100, 100, 100, 100, 0, 0, 100, 100, 100, 0, 100, 0,   0,   0,   0, 0, 0,   0,   0,   0,
    100, 0,   0,   0,   0, 0, 0,   0,   0,   0, 100, 0,   0,   0,   0, 0, 100, 100, 0,   0,
    100, 0,   0,   0,   0, 0, 100, 100, 0,   0, 100, 0,   0,   0,   0, 0, 100, 100, 0,   0,
    100, 0,   0,   0,   0, 0, 100, 100, 0,   0, 100, 0,   0,   0,   0, 0, 0,   0,   0,   0};

// ROS 1 test_constants.cpp, namespace tmap2 (rtest.cpp loads testmap2.yaml).
const std::vector<std::int8_t> kTmap2Content = {
    100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 0,   0,   0,   0,   0,
    0,   0,   0,   0,   0,   100, 100, 0,   100, 100, 100, 100, 100, 100, 100, 100, 0,   100,
    100, 0,   100, 0,   0,   0,   0,   0,   0,   100, 0,   100, 100, 0,   0,   0,   0,   0,
    0,   0,   0,   0,   0,   100, 100, 0,   0,   0,   0,   0,   0,   0,   0,   0,   0,   100,
    100, 0,   0,   0,   0,   0,   0,   0,   0,   0,   0,   100, 100, 0,   0,   0,   0,   0,
    0,   0,   0,   0,   0,   100, 100, 0,   0,   0,   0,   0,   0,   0,   0,   0,   0,   100,
    100, 0,   100, 0,   0,   0,   0,   0,   0,   100, 0,   100, 100, 0,   0,   0,   0,   0,
    0,   0,   0,   0,   0,   100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100};

TEST(MapServerConformance, Ros1UtestValidPngAndBmp) {
  for (const char* file : {"ros1_testmap.png", "ros1_testmap.bmp"}) {
    SCOPED_TRACE(file);
    const OccupancyGrid g = load_image(peer(file), 0.65, 0.1);
    EXPECT_EQ(g.width, 10);
    EXPECT_EQ(g.height, 10);
    EXPECT_EQ(g.data, kValidImageContent);
  }
}

TEST(MapServerConformance, Nav2MapIoValidPgmPngBmp) {
  for (const char* file : {"nav2_testmap.pgm", "nav2_testmap.png", "nav2_testmap.bmp"}) {
    SCOPED_TRACE(file);
    const OccupancyGrid g = load_image(peer(file), 0.65, 0.196);
    EXPECT_EQ(g.width, 10);
    EXPECT_EQ(g.height, 10);
    EXPECT_EQ(g.data, kValidImageContent);
  }
}

std::vector<unsigned> count_values(const OccupancyGrid& g) {
  std::vector<unsigned> counts(256, 0);
  for (const std::int8_t v : g.data) ++counts[static_cast<unsigned char>(v)];
  return counts;
}

TEST(MapServerConformance, Ros1UtestSpectrumModes) {
  const std::vector<unsigned> trinary =
      count_values(load_image(peer("ros1_spectrum.png"), 0.65, 0.1, MapMode::kTrinary));
  EXPECT_EQ(trinary[100], 90u);
  EXPECT_EQ(trinary[0], 26u);
  EXPECT_EQ(trinary[255], 140u);
  const std::vector<unsigned> scale =
      count_values(load_image(peer("ros1_spectrum.png"), 0.65, 0.1, MapMode::kScale));
  EXPECT_EQ(scale[100], 90u);
  EXPECT_EQ(scale[0], 26u);
  unsigned scaled = 0;
  for (unsigned i = 1; i < 100; ++i) scaled += scale[i];
  EXPECT_EQ(scaled, 140u);
  const std::vector<unsigned> raw =
      count_values(load_image(peer("ros1_spectrum.png"), 0.65, 0.1, MapMode::kRaw));
  for (unsigned i = 0; i < raw.size(); ++i) EXPECT_EQ(raw[i], 1u) << i;
}

TEST(MapServerConformance, YamlsWithOriginYawLoad) {
  // Every YAML of both suites has a yaw of +-1 rad: read as the peers do (nav2's loadValidYAML).
  const MapServerMetadata ros1 = read_map_server_yaml(peer("ros1_testmap.yaml"));
  EXPECT_DOUBLE_EQ(ros1.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(ros1.origin_map.x_m, 2.0);
  EXPECT_DOUBLE_EQ(ros1.origin_map.y_m, 3.0);
  EXPECT_DOUBLE_EQ(ros1.origin_map.yaw_rad, 1.0);
  EXPECT_FALSE(ros1.negate);
  EXPECT_EQ(ros1.mode, MapMode::kTrinary);
  const MapServerMetadata nav2 = read_map_server_yaml(peer("nav2_testmap.yaml"));
  EXPECT_EQ(nav2.image_path, peer("nav2_testmap.png"));
  EXPECT_DOUBLE_EQ(nav2.free_thresh, 0.196);
  EXPECT_DOUBLE_EQ(nav2.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(nav2.origin_map.yaw_rad, 1.0);
  // rtest.cpp: testmap2.yaml (negate 1, thresholds 0.5 / 0.2) gives tmap2's content.
  const MapServerMetadata meta2 = read_map_server_yaml(peer("ros1_testmap2.yaml"));
  EXPECT_DOUBLE_EQ(meta2.origin_map.yaw_rad, -1.0);
  const OccupancyGrid g2 = occupancy_from_image(read_map_image(meta2.image_path), meta2);
  EXPECT_EQ(g2.width, 12);
  EXPECT_EQ(g2.height, 12);
  EXPECT_EQ(g2.data, kTmap2Content);
}

TEST(MapServerConformance, MapWithOriginYawLoadsAsItsRotatedImage) {
  TempDir dir;
  // 60 x 30 px of floor, a wall pixel column at image x = 5 (map x 0.5 m before rotation).
  std::vector<std::uint8_t> px(60 * 30, 254);
  for (int y = 0; y < 30; ++y) px[static_cast<std::size_t>(y) * 60 + 5] = 0;
  dir.write_pgm("m.pgm", 60, 30, px);
  const World w = load_world(
      dir.write("m.yaml",
                "image: m.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 1.5707963267948966]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  EXPECT_TRUE(w.warnings.empty());
  ASSERT_EQ(w.grid.width, 30);
  ASSERT_EQ(w.grid.height, 60);
  EXPECT_NEAR(w.grid.origin_map.x(), -2.0, 1e-9);
  EXPECT_NEAR(w.grid.origin_map.y(), 2.0, 1e-9);
  // The wall column is now a row at map y = 2.0 + 0.55: tall everywhere along x.
  for (double x = -1.95; x < 1.0; x += 0.1) {
    EXPECT_GT(w.grid.at(Vec2(x, 2.55)), 1.0f) << x;
    EXPECT_EQ(w.grid.at(Vec2(x, 3.55)), 0.0f) << x;
  }
}

// A PNG written with libpng's full API, so that the test controls bit depth, gAMA and tRNS.
void write_png(const std::string& path, int width, int height, int colour_type, int bit_depth,
               const std::vector<std::uint8_t>& bytes, double gamma = 0.0,
               const png_color_16* trns = nullptr) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, colour_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (gamma > 0.0) png_set_gAMA(png, info, gamma);
  if (trns != nullptr) png_set_tRNS(png, info, nullptr, 0, const_cast<png_color_16*>(trns));
  png_write_info(png, info);
  const std::size_t row = bytes.size() / static_cast<std::size_t>(height);
  for (int y = 0; y < height; ++y) {
    png_write_row(png, bytes.data() + row * static_cast<std::size_t>(y));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(MapServerConformance, PngValuesAreReadRawWithoutGamma) {
  TempDir dir;
  // map_saver's unknown grey 205 must stay unknown (libpng's simplified API made it 231 = free).
  write_png(dir.file("g8.png"), 3, 1, PNG_COLOR_TYPE_GRAY, 8, {0, 205, 254}, 1.0);
  EXPECT_EQ(load_image(dir.file("g8.png"), 0.65, 0.196).data,
            (std::vector<std::int8_t>{100, -1, 0}));
  // 16 bits without gAMA/sRGB: the high byte, as SDL_image's png_set_strip_16.
  write_png(dir.file("g16.png"), 3, 1, PNG_COLOR_TYPE_GRAY, 16, {0, 0, 205, 205, 254, 254});
  EXPECT_EQ(load_image(dir.file("g16.png"), 0.65, 0.196).data,
            (std::vector<std::int8_t>{100, -1, 0}));
  EXPECT_EQ(load_image(dir.file("g16.png"), 0.65, 0.196, MapMode::kRaw).data,
            (std::vector<std::int8_t>{0, 205 - 256, 254 - 256}));
}

TEST(MapServerConformance, GreyAlphaAndTrnsPngsInTrinaryModeAsThePeers) {
  TempDir dir;
  // Grey+alpha becomes RGBA in SDL_image and GraphicsMagick: trinary averages g, g, g, a, so
  // opaque black is (0 + 0 + 0 + 255) / 4 = 63.75 -> occ 0.75 -> occupied (it was unknown).
  write_png(dir.file("ga.png"), 2, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {0, 255, 255, 255});
  EXPECT_EQ(load_image(dir.file("ga.png"), 0.65, 0.196).data, (std::vector<std::int8_t>{100, 0}));
  // Grey with a tRNS colour (grey 128 transparent): the other pixels are opaque.
  png_color_16 key{};
  key.gray = 128;
  write_png(dir.file("trns.png"), 3, 1, PNG_COLOR_TYPE_GRAY, 8, {0, 255, 128}, 0.0, &key);
  const OccupancyGrid t = load_image(dir.file("trns.png"), 0.65, 0.196);
  EXPECT_EQ(t.data[0], 100);
  EXPECT_EQ(t.data[1], 0);
  // (128 * 3 + 0) / 4 = 96 -> occ 0.62 -> unknown.
  EXPECT_EQ(t.data[2], -1);
}

TEST(MapServerConformance, UnknownYamlKeyIsAWarning) {
  TempDir dir;
  dir.write_pgm("m.pgm", 40, 40, std::vector<std::uint8_t>(1600, 254));
  const std::string yaml = dir.write(
      "m.yaml",
      "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\ncolour: red\n");
  const World w = load_world(yaml);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("unknown key 'colour' ignored"), std::string::npos);
  EXPECT_NE(w.warnings[0].find(yaml), std::string::npos);
}

TEST(MapServerConformance, PpmAndAsciiNetpbm) {
  TempDir dir;
  dir.write("m.ppm", std::string("P6\n2 1\n255\n") + std::string("\0\0\0\xff\xff\xff", 6));
  EXPECT_EQ(load_image(dir.file("m.ppm"), 0.65, 0.196).data, (std::vector<std::int8_t>{100, 0}));
  dir.write("a.ppm", "P3\n2 1\n255\n255 255 255  205 205 205\n");
  EXPECT_EQ(load_image(dir.file("a.ppm"), 0.65, 0.196).data, (std::vector<std::int8_t>{0, -1}));
}

TEST(MapServerConformance, OriginYawRotatesTheGridAboutTheOrigin) {
  // A 3 x 2 grid (lower-left first): values 1..6.
  OccupancyGrid g;
  g.width = 3;
  g.height = 2;
  g.resolution_m = 1.0;
  g.origin_map = {10.0, 20.0};
  g.origin_yaw_rad = std::numbers::pi / 2;
  g.data = {1, 2, 3, 4, 5, 6};
  const OccupancyGrid r = axis_aligned(g);
  // +90 deg: the source x axis points along map y, the source y axis along -x.
  ASSERT_EQ(r.width, 2);
  ASSERT_EQ(r.height, 3);
  EXPECT_NEAR(r.origin_map.x(), 8.0, 1e-9);
  EXPECT_NEAR(r.origin_map.y(), 20.0, 1e-9);
  // Cell (i, j) of the source has its centre at (10 - (j + 0.5), 20 + (i + 0.5)).
  EXPECT_EQ(r.data, (std::vector<std::int8_t>{4, 1, 5, 2, 6, 3}));
  // yaw pi: the image turned upside down around the origin.
  g.origin_yaw_rad = std::numbers::pi;
  const OccupancyGrid p = axis_aligned(g);
  ASSERT_EQ(p.width, 3);
  ASSERT_EQ(p.height, 2);
  EXPECT_NEAR(p.origin_map.x(), 7.0, 1e-9);
  EXPECT_NEAR(p.origin_map.y(), 18.0, 1e-9);
  EXPECT_EQ(p.data, (std::vector<std::int8_t>{6, 5, 4, 3, 2, 1}));
  // A general yaw: cells not under any source cell are unknown.
  g.origin_yaw_rad = 0.3;
  const OccupancyGrid q = axis_aligned(g);
  EXPECT_GT(q.width * q.height, 6);
  int unknown = 0;
  for (const std::int8_t v : q.data) unknown += v == -1;
  EXPECT_GT(unknown, 0);
}

}  // namespace
}  // namespace rb5::sim
