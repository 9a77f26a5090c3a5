// The simulator's inputs bounded before they are trusted (issue 9): a world of many polygon
// vertices or many aliased walls costs its shapes' own area, a FIFO given as a world is refused,
// a camera beyond the depth image limit is refused before its tables are allocated, and the run
// report checks every write (a full disk is an error naming the file).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/polygon.hpp"
#include "sim/depth_camera.hpp"
#include "sim/run_report.hpp"
#include "sim/simulation.hpp"
#include "sim/world_loader.hpp"
#include "test_files.hpp"

namespace rb5::sim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// A star of `n` vertices (radius alternating r_out, r_in) around (cx, cy).
std::vector<Vec2> star_points(int n, double cx, double cy, double r_out, double r_in) {
  std::vector<Vec2> points;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const double r = i % 2 == 0 ? r_out : r_in;
    points.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return points;
}

// As YAML points, exactly (17 digits).
std::string yaml_points(const std::vector<Vec2>& points) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (std::size_t i = 0; i < points.size(); ++i) {
    s << (i ? ", " : "") << "[" << points[i].x() << ", " << points[i].y() << "]";
  }
  s << "]";
  return s.str();
}

std::string star(int n, double cx, double cy, double r_out, double r_in) {
  return yaml_points(star_points(n, cx, cy, r_out, r_in));
}

std::string world_with(const std::string& walls, double resolution_m = 0.05,
                       const std::string& start = "{x_m: 1.0, y_m: 1.0, yaw_deg: 0}") {
  std::ostringstream s;
  s << "rb5_world: 1\nname: many\nresolution_m: " << resolution_m << "\nstart: " << start
    << "\nwalls:\n"
    << walls;
  return s.str();
}

TEST(InputBounds, ManyVertexPolygonCostsItsOwnArea) {
  TempDir dir;
  // A 300-vertex star, 40 m across at 5 cm: 640 000 cells in its bounding box; the old loader
  // tested all 300 edges for each of them (about 2e8 tests, minutes in a sanitizer build).
  const std::string walls = "  - polygon: " + star(300, 30.0, 30.0, 20.0, 17.0) + "\n";
  const World w = load_world(dir.write("star.yaml", world_with(walls)));
  const double bbox_cells = std::pow(40.0 / w.grid.resolution_m, 2);
  std::size_t filled = 0;
  for (float h : w.grid.height_m) filled += h > 0.0f ? 1 : 0;
  EXPECT_GT(filled, 0.5 * bbox_cells);  // the star is mostly solid: the test is not vacuous
  // Each cell once plus each row against each edge: 640 000 + 800 x 300, not 640 000 x 300.
  EXPECT_LT(static_cast<double>(w.rasterise_tests), 1.2 * bbox_cells + 800 * 300 + 1000);
  RecordProperty("rasterise_tests", std::to_string(w.rasterise_tests));
}

TEST(InputBounds, ScanlineRasterisationMatchesThePointTests) {
  TempDir dir;
  // A concave polygon and a zig-zag thick polyline, checked cell by cell against the plain
  // point-in-polygon and distance tests the loader used before.
  const std::string poly = star(40, 6.0, 6.0, 4.0, 1.5);
  const std::string walls = "  - polygon: " + poly +
                            "\n  - polyline: [[1, 1], [11, 3], [2, 7], [10.5, 11.2]]\n"
                            "    thickness_m: 0.3\n  - circle: {centre: [3, 9], radius_m: 0.5}\n"
                            "  - polyline: [[3, 9], [3, 9.01]]\n    thickness_m: 1.0\n";
  const World w = load_world(
      dir.write("mix.yaml", world_with(walls, 0.1, "{x_m: 20.0, y_m: 1.0, yaw_deg: 0}")));
  const std::vector<Vec2> polygon = star_points(40, 6.0, 6.0, 4.0, 1.5);
  const std::vector<Vec2> line{{1, 1}, {11, 3}, {2, 7}, {10.5, 11.2}};
  int mismatches = 0;
  for (int iy = 0; iy < w.grid.height; ++iy) {
    for (int ix = 0; ix < w.grid.width; ++ix) {
      const Vec2 c = w.grid.centre_of(ix, iy);
      bool in = point_in_polygon(polygon, c) || (c - Vec2(3, 9)).norm() <= 0.5 ||
                std::sqrt(squared_distance_to_segment(c, {3, 9}, {3, 9.01})) <= 0.5;
      for (std::size_t k = 0; k + 1 < line.size(); ++k) {
        in = in || std::sqrt(squared_distance_to_segment(c, line[k], line[k + 1])) <= 0.15;
      }
      if (in != (w.grid.at(ix, iy) > 0.0f)) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(InputBounds, ManyAliasedDiagonalWallsCostTheirOwnArea) {
  TempDir dir;
  // 200 copies of one 50 m diagonal wall: each one's bounding box is 500 000 cells at 5 cm, all
  // of which the old loader tested (1e8 tests for the world).
  std::string walls;
  for (int i = 0; i < 200; ++i) walls += "  - polyline: [[2, 2], [37.4, 37.4]]\n";
  const World w = load_world(dir.write("aliased.yaml", world_with(walls)));
  // Per wall and row: 6 tests for the row's extent, then about 0.3 m / 5 cm + 3 cells of slack.
  const double rows = (35.4 + 0.2) / 0.05 + 2;
  EXPECT_LT(static_cast<double>(w.rasterise_tests), 200 * rows * 20);
  RecordProperty("rasterise_tests", std::to_string(w.rasterise_tests));
  const GridIndex mid = w.grid.cell_of({20.0, 20.0});
  EXPECT_GT(w.grid.at(mid.ix, mid.iy), 0.0f);
}

TEST(InputBounds, WorldBeyondTheCellLimitIsRefusedBeforeAllocating) {
  TempDir dir;
  // 300 m x 300 m at 5 cm: 3.6e7 cells, which the old limit (1e8) let through (~1.5 GB of maps).
  const std::string walls = "  - polyline: [[0, 0], [300, 300]]\n";
  EXPECT_THAT(error_of([&] { load_world(dir.write("big.yaml", world_with(walls))); }),
              HasSubstr("cells (at most 2e+07"));
}

TEST(InputBounds, FifoAsWorldIsRefused) {
  TempDir dir;
  const std::string fifo = dir.file("world.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(error_of([&] { load_world(fifo); }), HasSubstr("is a FIFO, not a regular file"));
}

TEST(InputBounds, NonFiniteMapWallHeightIsRefused) {
  TempDir dir;
  const std::string path = dir.write("w.yaml", world_with("  - polyline: [[0, 0], [6, 0]]\n"));
  WorldLoadOptions options;
  options.map_wall_height_m = std::nan("");
  EXPECT_THAT(error_of([&] { load_world(path, options); }), HasSubstr("map wall height nan"));
  options.map_wall_height_m = -1.0;
  EXPECT_THAT(error_of([&] { load_world(path, options); }), HasSubstr("must be a finite number"));
}

TEST(InputBounds, CameraBeyondTheLimitIsRefusedBeforeAllocating) {
  CameraConfig camera;
  camera.intrinsics.width_px = 10000;
  camera.intrinsics.height_px = 10000;
  // Before the fix: 2.4 GB of pixel tables, then no error at all from the camera.
  EXPECT_THAT(error_of([&] { DepthCamera(camera, DepthNoiseConfig{}, 1); }),
              HasSubstr("10000 x 10000 px is not in [1, 4096]"));
}

// A short run of the small world, for the report tests.
struct SmallRun {
  TempDir dir;
  World world;
  std::unique_ptr<Simulation> sim;
  SmallRun() {
    world = load_world(dir.write("w.yaml", world_with("  - polyline: [[0, 0], [6, 0], [6, 3], "
                                                      "[0, 3]]\n    closed: true\n")));
    SimulationConfig config;
    config.max_time_s = 1.0;
    sim = std::make_unique<Simulation>(world, config);
    sim->run();
  }
};

TEST(InputBounds, RunReportChecksEveryWrite) {
  SmallRun run;
  const std::string good = run.dir.file("good");
  write_run_report(*run.sim, good);
  EXPECT_GT(std::filesystem::file_size(good + "/metrics.json"), 100u);
  for (const char* name : {"metrics.json", "coverage_stack.json", "trajectory.csv",
                           "exploration.svg", "exploration.png"}) {
    // The file on a full disk: /dev/full takes the open and fails the writes with ENOSPC.
    const std::string out = run.dir.file(std::string("full_") + name);
    std::filesystem::create_directories(out);
    std::filesystem::create_symlink("/dev/full", out + "/" + name);
    EXPECT_THAT(error_of([&] { write_run_report(*run.sim, out); }), HasSubstr(name))
        << name << " on a full disk was not reported";
  }
}

TEST(InputBounds, OutputFolderIsCheckedBeforeTheRun) {
  TempDir dir;
  const std::string file = dir.write("not_a_folder", "x");
  EXPECT_THAT(error_of([&] { prepare_output_folder(file); }), HasSubstr("is not a folder"));
  EXPECT_THAT(error_of([&] { prepare_output_folder(file + "/sub"); }),
              HasSubstr("cannot create the output folder"));
  EXPECT_NO_THROW(prepare_output_folder(dir.file("new/sub")));
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("new/sub")));
  EXPECT_TRUE(std::filesystem::is_empty(dir.file("new/sub")));  // the probe is gone
}

}  // namespace
}  // namespace rb5::sim
