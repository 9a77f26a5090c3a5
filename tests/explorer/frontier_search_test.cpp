// The frontier search seam on hand-drawn grids: the nearest reachable frontier and its path, a
// blacklisted target skipped, a frontier behind a gap narrower than the robot approached.
#include "explorer/frontier_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "config/config.hpp"

namespace rb5 {
namespace {

void paint_free(ExploredGrid& grid, double x0, double y0, double x1, double y1) {
  grid.mark_footprint_free(Pose2{0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0}, 0.5 * (x1 - x0),
                           0.5 * (y1 - y0));
}

// Marks obstacle points (map frame) occupied: a scan from the origin seeing nothing free.
void paint_occupied(ExploredGrid& grid, const std::vector<Vec2>& points_map) {
  Scan scan;
  for (const Vec2& p : points_map) scan.points.push_back(ScanPoint{p, 0.0, 0.0});
  scan.free_space.bearing_min_rad = 0.0;
  scan.free_space.bearing_step_rad = 0.01;
  scan.free_space.range_m.assign(1, 0.01);
  scan.free_space.observed.assign(1, true);
  scan.range_limit_m = 0.01;
  grid.mark_scan(scan, Pose2{0.0, 0.0, 0.0});
}

// A 3 m wide corridor between walls, seen free from x = -2 to 8 m, unknown beyond both ends
// (the frontiers).
ExploredGrid corridor() {
  ExploredGrid grid(Vec2::Zero(), 30.0, 0.1);
  paint_free(grid, -2.0, -1.5, 8.0, 1.5);
  std::vector<Vec2> walls;
  for (double x = -2.5; x <= 8.5; x += 0.05)
    walls.emplace_back(x, 1.55), walls.emplace_back(x, -1.55);
  paint_occupied(grid, walls);
  return grid;
}

TEST(FrontierSearch, FindsTheNearestReachableFrontierWithAPathToIt) {
  const ExploredGrid grid = corridor();
  const Config p;
  const FrontierTarget t = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, p);
  ASSERT_TRUE(t.found);
  EXPECT_TRUE(t.real_frontier);
  EXPECT_GT(t.target_map.x(), 7.5);  // the east end, 3 m away (the west one is 7 m)
  ASSERT_FALSE(t.path_map.empty());
  EXPECT_NEAR((t.path_map.back() - t.target_map).norm(), 0.0, 1e-9);
  for (std::size_t i = 1; i < t.path_map.size(); ++i) {
    EXPECT_LT((t.path_map[i] - t.path_map[i - 1]).norm(), p.explorer.path_waypoint_spacing_m + 0.2);
  }
}

TEST(FrontierSearch, ABlacklistedTargetIsSkipped) {
  const ExploredGrid grid = corridor();
  const Config p;
  const FrontierTarget first = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, p);
  ASSERT_TRUE(first.found);
  // Give up the whole east end: the west end is chosen.
  std::vector<Vec2> blacklist;
  for (double y = -1.5; y <= 1.5; y += 0.5) blacklist.emplace_back(8.0, y);
  const FrontierTarget second = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, p, blacklist);
  ASSERT_TRUE(second.found);
  EXPECT_LT(second.target_map.x(), -1.5);
}

TEST(FrontierSearch, NothingLeftWhenEverythingIsSeen) {
  ExploredGrid grid(Vec2::Zero(), 10.0, 0.1);
  paint_free(grid, -5.0, -5.0, 5.0, 5.0);  // the whole grid: no unknown neighbour anywhere
  const FrontierTarget t = find_frontier(grid, Pose2{0.0, 0.0, 0.0}, Config{});
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.real_frontier);
  EXPECT_TRUE(t.path_map.empty());
}

// The clearance the search plans with is the plain brute-force inflation, bit for bit: for each
// cell of the touched box, min over the occupied cells within path_wall_distance_m + a cell of
// float(cell * hypot(dx, dy)), +inf beyond (the search stamps a precomputed offset table).
TEST(FrontierSearch, ClearanceIsThePlainInflationBitForBit) {
  ExploredGrid grid = corridor();
  // Pillars and a jagged wall piece inside the corridor, and walls at the grid's touched edge.
  std::vector<Vec2> extra;
  for (double x = 0.0; x <= 6.0; x += 1.37) extra.emplace_back(x, 0.31 * x - 0.9);
  for (double y = -1.5; y <= 1.5; y += 0.05) extra.emplace_back(-2.45, y);
  paint_occupied(grid, extra);
  const Config config;
  FrontierSearchBuffers buffers;
  const FrontierTarget t = find_frontier(grid, Pose2{3.0, 0.2, 0.0}, config, {}, buffers);
  EXPECT_TRUE(t.found);
  const GridIndex lo{grid.touched_min().ix - 1, grid.touched_min().iy - 1};
  const GridIndex hi{grid.touched_max().ix + 1, grid.touched_max().iy + 1};
  const int w = hi.ix - lo.ix + 1;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(hi.iy - lo.iy + 1);
  std::vector<float> want(n, std::numeric_limits<float>::infinity());
  const int r = static_cast<int>(std::ceil(config.explorer.path_wall_distance_m / 0.1)) + 1;
  std::size_t occupied = 0;
  for (int iy = lo.iy; iy <= hi.iy; ++iy) {
    for (int ix = lo.ix; ix <= hi.ix; ++ix) {
      if (grid.at(GridIndex{ix, iy}) != CellState::kOccupied) continue;
      ++occupied;
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const int jx = ix + dx, jy = iy + dy;
          if (jx < lo.ix || jy < lo.iy || jx > hi.ix || jy > hi.iy) continue;
          float& c = want[static_cast<std::size_t>(jy - lo.iy) * static_cast<std::size_t>(w) +
                          static_cast<std::size_t>(jx - lo.ix)];
          c = std::min(c, static_cast<float>(grid.cell_m() * std::hypot(dx, dy)));
        }
      }
    }
  }
  ASSERT_GT(occupied, 200u);
  ASSERT_EQ(buffers.clearance.size(), n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(buffers.clearance[i], want[i]) << "cell " << i;
}

}  // namespace
}  // namespace rb5
