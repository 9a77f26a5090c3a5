// The map_server loader against map_server's own rules (ROS 1 image_loader.cpp).
#include "sim/map_server_map.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>

#include "sim/world.hpp"
#include "sim/world_loader.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using testing::TempDir;

std::string yaml(const std::string& image, const std::string& extra = "",
                 const std::string& mode = "trinary", int negate = 0) {
  return "image: " + image +
         "\nresolution: 0.1\norigin: [-1.5, 2.0, 0.0]\nnegate: " + std::to_string(negate) +
         "\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: " + mode + "\n" + extra;
}

OccupancyGrid load(const std::string& yaml_path) {
  const MapServerMetadata meta = read_map_server_yaml(yaml_path);
  return occupancy_from_image(read_map_image(meta.image_path), meta);
}

// One row of grey values: 0 (black), 50, 100, 128, 205, 230, 254, 255.
const std::vector<std::uint8_t> kGreys = {0, 50, 100, 128, 205, 230, 254, 255};

TEST(MapServerMap, TrinaryThresholds) {
  TempDir dir;
  dir.write_pgm("m.pgm", 8, 1, kGreys);
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm")));
  // occ = (255 - v) / 255: 1.0 .80 .61 .50 .196 .098 .004 0 -> >0.65 occupied, <0.196 free.
  const std::vector<std::int8_t> expected = {100, 100, -1, -1, -1, 0, 0, 0};
  EXPECT_EQ(g.data, expected);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(g.origin_map.x(), -1.5);
  EXPECT_DOUBLE_EQ(g.origin_map.y(), 2.0);
}

TEST(MapServerMap, NegateSwapsBlackAndWhite) {
  TempDir dir;
  dir.write_pgm("m.pgm", 8, 1, kGreys);
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm", "", "trinary", 1)));
  // negate: v -> 255 - v: occ = v / 255: 0 .196 .39 .50 .80 .90 .996 1.
  const std::vector<std::int8_t> expected = {0, -1, -1, -1, 100, 100, 100, 100};
  EXPECT_EQ(g.data, expected);
}

TEST(MapServerMap, ScaleInterpolatesBetweenThresholds) {
  TempDir dir;
  dir.write_pgm("m.pgm", 8, 1, kGreys);
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm", "", "scale")));
  EXPECT_EQ(g.data[0], 100);
  EXPECT_EQ(g.data[1], 100);
  // v = 100: occ = 155/255 = 0.6078: 1 + 98 (0.6078 - 0.196) / (0.65 - 0.196) = 89.9 -> 89.
  EXPECT_EQ(g.data[2], 89);
  // v = 128: occ = 0.498 -> 1 + 98 * 0.6652 = 66.2 -> 66.
  EXPECT_EQ(g.data[3], 66);
  // v = 205: occ = 0.19608 (just above free_thresh) -> 1.
  EXPECT_EQ(g.data[4], 1);
  EXPECT_EQ(g.data[5], 0);
  EXPECT_EQ(g.data[7], 0);
}

TEST(MapServerMap, RawKeepsTheValueAndWrapsAsInt8) {
  TempDir dir;
  dir.write_pgm("m.pgm", 8, 1, kGreys);
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm", "", "raw")));
  EXPECT_EQ(g.data[0], 0);
  EXPECT_EQ(g.data[1], 50);
  EXPECT_EQ(g.data[2], 100);
  EXPECT_EQ(g.data[3], -128);  // 128 as int8
  EXPECT_EQ(g.data[4], -51);   // 205 as int8
  const OccupancyGrid n = load(dir.write("n.yaml", yaml("m.pgm", "", "raw", 1)));
  EXPECT_EQ(n.data[7], 0);  // 255 negated
  EXPECT_EQ(n.data[6], 1);  // 254 negated
}

TEST(MapServerMap, ImageTopRowIsTheMapsLastRow) {
  TempDir dir;
  // 2 x 3 image: top row black (occupied), others white.
  dir.write_pgm("m.pgm", 2, 3, {0, 0, 255, 255, 255, 255});
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm")));
  ASSERT_EQ(g.width, 2);
  ASSERT_EQ(g.height, 3);
  EXPECT_EQ(g.data[0], 0);    // map row 0 = image bottom row
  EXPECT_EQ(g.data[4], 100);  // map row 2 = image top row
  EXPECT_EQ(g.data[5], 100);
  // And in the world: the occupied cells are at the top, at origin + (row + 0.5) * resolution.
  const World w = world_from_occupancy(g, {}, "m", "m.yaml");
  EXPECT_GT(w.grid.at(Vec2(-1.45, 2.25)), 0.0f);
  EXPECT_EQ(w.grid.at(Vec2(-1.45, 2.05)), 0.0f);
}

TEST(MapServerMap, AsciiPgmAndMaxval) {
  TempDir dir;
  dir.write("m.pgm", "P2\n# ascii\n3 1\n15\n0 15 3\n");
  const OccupancyGrid g = load(dir.write("m.yaml", yaml("m.pgm")));
  // maxval 15 scales to 255: 0 -> occupied, 15 -> free, 3 -> 51 (occ 0.8) -> occupied.
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{100, 0, 100}));
}

TEST(MapServerMap, PngGreyRgbAndAlpha) {
  TempDir dir;
  // RGBA: pixel 0 black opaque, pixel 1 white opaque, pixel 2 mid-grey transparent.
  const std::vector<std::uint8_t> rgba = {0, 0, 0, 255, 255, 255, 255, 255, 128, 128, 128, 0};
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = 3;
  img.height = 1;
  img.format = PNG_FORMAT_RGBA;
  ASSERT_TRUE(png_image_write_to_file(&img, dir.file("m.png").c_str(), 0, rgba.data(), 0, nullptr));
  // scale mode: colour channels only are averaged; the transparent grey pixel is unknown.
  const OccupancyGrid s = load(dir.write("s.yaml", yaml("m.png", "", "scale")));
  EXPECT_EQ(s.data, (std::vector<std::int8_t>{100, 0, -1}));
  // trinary mode: alpha is averaged in (map_server's quirk): (0+0+0+255)/4 = 63.75 -> occ 0.75.
  const OccupancyGrid t = load(dir.write("t.yaml", yaml("m.png")));
  EXPECT_EQ(t.data[0], 100);
  EXPECT_EQ(t.data[1], 0);
  // (128 * 3 + 0) / 4 = 96 -> occ 0.62 -> unknown.
  EXPECT_EQ(t.data[2], -1);
}

TEST(MapServerMap, BadFilesNameTheFileAndTheProblem) {
  TempDir dir;
  dir.write_pgm("m.pgm", 2, 2, {0, 255, 255, 0});
  const auto expect_error = [](const std::string& path, const std::string& what) {
    try {
      load_world(path);
      FAIL() << "no error for " << path;
    } catch (const WorldError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(dir.write("a.yaml", yaml("missing.pgm")), "missing image");
  expect_error(dir.write("b.yaml",
                         "image: m.pgm\nresolution: -0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
               "bad resolution");
  expect_error(dir.write("d.yaml", yaml("m.pgm", "", "fancy")), "invalid mode");
  expect_error(dir.write("e.yaml", "image: m.pgm\nresolution: 0.1\n"), "missing required key");
  expect_error(dir.write("f.yaml", "image: [m.pgm\n"), "not valid YAML");
  dir.write("bad.pgm", "P5\n4 4\n255\nab");
  expect_error(dir.write("g.yaml", yaml("bad.pgm")), "truncated binary netpbm data");
  dir.write("text.pgm", "hello");
  expect_error(dir.write("h.yaml", yaml("text.pgm")), "unsupported image format");
  expect_error(dir.file("nonexistent.yaml"), "cannot open");
}

TEST(MapServerMap, SharedBuildingMapsLoad) {
  const std::filesystem::path maps = std::filesystem::path(RB5_SHARED_DATA_DIR) / "maps";
  if (!std::filesystem::is_directory(maps)) {
    GTEST_SKIP() << "shared data folder " << maps << " is absent: skipping the real maps";
  }
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(maps)) {
    for (const auto& file : std::filesystem::directory_iterator(entry.path())) {
      if (file.path().extension() != ".yaml") continue;
      SCOPED_TRACE(file.path().string());
      const World w = load_world(file.path().string());
      EXPECT_GT(w.grid.width, 100);
      EXPECT_GT(w.grid.height, 100);
      // The automatic start is collision-free, in the map.
      EXPECT_TRUE(w.grid.contains(w.grid.cell_of(w.start_map.position()).ix,
                                  w.grid.cell_of(w.start_map.position()).iy));
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 13);  // every map folder except mine_topologies (text grids) has a YAML
}

}  // namespace
}  // namespace rb5::sim
