// Saying what the building is in a map that marks its outside free: a boundary polygon, or the
// free space connected to the image border.
#include "sim/map_outside.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world.hpp"
#include "sim/world_loader.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using testing::TempDir;

// 20 x 20 m at 0.1 m, all free, with a building: walls 0.2 m thick around [5, 15] x [5, 15] and
// a gap of door_m in its bottom wall (centred at x = 10).
OccupancyGrid building(double door_m) {
  OccupancyGrid g;
  g.width = g.height = 200;
  g.resolution_m = 0.1;
  g.data.assign(200 * 200, 0);
  for (int iy = 0; iy < 200; ++iy) {
    for (int ix = 0; ix < 200; ++ix) {
      const double x = (ix + 0.5) * 0.1, y = (iy + 0.5) * 0.1;
      const bool in_outer = x > 5.0 && x < 15.0 && y > 5.0 && y < 15.0;
      const bool in_inner = x > 5.2 && x < 14.8 && y > 5.2 && y < 14.8;
      const bool door = y < 5.2 && std::abs(x - 10.0) < 0.5 * door_m;
      if (in_outer && !in_inner && !door) g.data[static_cast<std::size_t>(iy * 200 + ix)] = 100;
    }
  }
  return g;
}

std::int8_t at(const OccupancyGrid& g, double x, double y) {
  return g.data[static_cast<std::size_t>(static_cast<int>(y / 0.1) * g.width +
                                         static_cast<int>(x / 0.1))];
}

TEST(MapOutside, PolygonMasksEverythingOutsideIt) {
  OccupancyGrid g = building(0.9);
  const std::size_t changed =
      mask_outside_polygon(g, {{5.0, 5.0}, {15.0, 5.0}, {15.0, 15.0}, {5.0, 15.0}});
  EXPECT_EQ(changed, 200u * 200u - 100u * 100u);
  EXPECT_EQ(at(g, 2.0, 2.0), -1);
  EXPECT_EQ(at(g, 10.0, 10.0), 0);
  EXPECT_EQ(at(g, 5.1, 10.0), 100);
}

TEST(MapOutside, FreeSpaceConnectedToTheBorderIsOutside) {
  OccupancyGrid g = building(0.9);  // a door narrower than the 3 m default holds
  EXPECT_GT(mask_outside_from_border(g), 20000u);
  EXPECT_EQ(at(g, 1.0, 1.0), -1);
  EXPECT_EQ(at(g, 4.95, 10.0), -1);  // right up to the wall
  EXPECT_EQ(at(g, 10.0, 10.0), 0);
  EXPECT_EQ(at(g, 10.0, 5.3), 0);  // just inside the door
  EXPECT_EQ(at(g, 5.1, 10.0), 100);
  // A 4 m opening is wider than the gap: the flood enters the building.
  OccupancyGrid open = building(4.0);
  mask_outside_from_border(open);
  EXPECT_EQ(at(open, 10.0, 10.0), -1);
  // ... unless the gap is set wider.
  OccupancyGrid wide = building(4.0);
  mask_outside_from_border(wide, 5.0);
  EXPECT_EQ(at(wide, 10.0, 10.0), 0);
}

TEST(MapOutside, BoundaryInputsAreCheckedWithClearErrors) {
  EXPECT_EQ(boundary_from_numbers({0, 0, 1, 0, 1, 1}).size(), 3u);
  EXPECT_THROW(boundary_from_numbers({0, 0, 1, 0}), WorldError);
  EXPECT_THROW(boundary_from_numbers({0, 0, 1, 0, 1}), WorldError);
  EXPECT_THROW(boundary_from_numbers({0, 0, 1, 0, 1, NAN}), WorldError);
  TempDir dir;
  EXPECT_EQ(read_boundary_file(dir.write("b.yaml", "boundary: [[0, 0], [4, 0], [4, 3]]\n")).size(),
            3u);
  const std::string bad = dir.write("bad.yaml", "boundary: [[0, 0], [4]]\n");
  try {
    read_boundary_file(bad);
    FAIL() << "no error";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ": boundary[1]: expected [x, y]"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_boundary_file(dir.file("missing.yaml")), WorldError);
}

TEST(MapOutside, LoadWorldAppliesThemAndTheBoundaryBecomesV) {
  TempDir dir;
  // 12 x 12 m of free space with a 6 x 6 m building in the middle (image top row first).
  std::vector<std::uint8_t> px(120 * 120, 254);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 120; ++x) {
      const bool ring =
          (x >= 30 && x < 90 && y >= 30 && y < 90) && !(x >= 32 && x < 88 && y >= 32 && y < 88);
      if (ring) px[static_cast<std::size_t>(y * 120 + x)] = 0;
    }
  }
  dir.write_pgm("m.pgm", 120, 120, px);
  const std::string yaml = dir.write(
      "m.yaml",
      "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n");
  WorldLoadOptions o;
  o.map_outside_from_border = true;
  const World w = load_world(yaml, o);
  EXPECT_EQ(w.grid.unknown[w.grid.index(5, 5)], 1);
  EXPECT_EQ(w.grid.unknown[w.grid.index(60, 60)], 0);
  // The start is inside the building (the outside is gone).
  EXPECT_GT(w.start_map.x_m, 3.2);
  EXPECT_LT(w.start_map.x_m, 8.8);
  WorldLoadOptions p;
  p.map_boundary_map = {{3.0, 3.0}, {9.0, 3.0}, {9.0, 9.0}, {3.0, 9.0}};
  const World v = load_world(yaml, p);
  EXPECT_EQ(v.boundary_map.size(), 4u);
  EXPECT_EQ(v.grid.unknown[v.grid.index(5, 5)], 1);
  EXPECT_EQ(v.grid.unknown[v.grid.index(60, 60)], 0);
}

}  // namespace
}  // namespace rb5::sim
