// The frontier search seam on hand-drawn grids: the nearest reachable frontier and its path, a
// blacklisted target skipped, a frontier behind a gap narrower than the robot approached; the
// Explorer's choice with the layer off (retry of given-up targets before done).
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

// Both ends of the corridor given up (trips there failed) and passed as not to ask for (tried
// already: the robot reaches them by itself): done. Passed as given up only, as the Explorer did
// before: help for the nearer end.
TEST(FrontierSearch, FrontiersTriedAlreadyAreNotAskedForDone) {
  const ExploredGrid grid = corridor();
  std::vector<Vec2> blacklist;
  for (double y = -1.5; y <= 1.5; y += 0.5)
    blacklist.emplace_back(8.0, y), blacklist.emplace_back(-2.0, y);
  FrontierSearchBuffers buffers;
  const FrontierTarget asked =
      find_frontier(grid, Pose2{5.0, 0.0, 0.0}, Config{}, blacklist, blacklist, buffers);
  EXPECT_FALSE(asked.real_frontier);
  // Given up as targets but still worth asking for (the shorter form): help for the nearer end.
  const FrontierTarget t = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, Config{}, blacklist);
  EXPECT_TRUE(t.real_frontier);
  EXPECT_FALSE(t.found);
  EXPECT_TRUE(t.approach_found);
  EXPECT_GT(t.frontier_map.x(), 7.5);
}

TEST(FrontierSearch, NothingLeftWhenEverythingIsSeen) {
  ExploredGrid grid(Vec2::Zero(), 10.0, 0.1);
  paint_free(grid, -5.0, -5.0, 5.0, 5.0);  // the whole grid: no unknown neighbour anywhere
  const FrontierTarget t = find_frontier(grid, Pose2{0.0, 0.0, 0.0}, Config{});
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.real_frontier);
  EXPECT_TRUE(t.path_map.empty());
}

// A 7 m x 7 m room, walls seen all round, every cell free except an unseen square in the middle
// of `side_m` (the floor under a table the camera never hit).
ExploredGrid room_with_unseen_patch(double side_m) {
  ExploredGrid grid(Vec2::Zero(), 12.0, 0.1);
  paint_free(grid, -3.5, -3.5, 3.5, 3.5);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const Vec2 c = grid.centre_of({ix, iy});
      if (std::abs(c.x() - 1.5) < 0.5 * side_m && std::abs(c.y()) < 0.5 * side_m)
        grid.set_cell({ix, iy}, CellState::kUnknown);
    }
  }
  std::vector<Vec2> walls;
  for (double s = -3.6; s <= 3.6; s += 0.05) {
    walls.emplace_back(s, 3.55), walls.emplace_back(s, -3.55);
    walls.emplace_back(3.55, s), walls.emplace_back(-3.55, s);
  }
  paint_occupied(grid, walls);
  return grid;
}

TEST(FrontierSearch, AnEnclosedUnseenPatchUnderTheMinimumIsNothingLeft) {
  const ExploredGrid grid = room_with_unseen_patch(0.4);  // 16 cells: 0.16 m^2
  Config c;
  c.explorer.frontier_min_unknown_m2 = 0.5;  // the rule on (off by default)
  const FrontierTarget t = find_frontier(grid, Pose2{-2.0, 0.0, 0.0}, c);
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.real_frontier);  // done, not a request for help
  // The rule off: the patch is a target (the old answer).
  c.explorer.frontier_min_unknown_m2 = 0.0;
  const FrontierTarget old = find_frontier(grid, Pose2{-2.0, 0.0, 0.0}, c);
  EXPECT_TRUE(old.found);
  // A patch of 1.4 m x 1.4 m is worth going to with the rule on.
  c.explorer.frontier_min_unknown_m2 = 0.5;
  const FrontierTarget large = find_frontier(room_with_unseen_patch(1.4), Pose2{-2.0, 0.0, 0.0}, c);
  ASSERT_TRUE(large.found);
  EXPECT_NEAR(large.target_map.x(), 0.8, 0.2);
}

// The corridor's east end closed by a wall with a 0.4 m gap (narrower than the robot) into a
// seen strip and unknown beyond: not reachable, worth a person's help once.
TEST(FrontierSearch, AFrontierAPersonWasAskedForIsNotAskedForAgain) {
  ExploredGrid grid = corridor();
  paint_free(grid, 8.0, -1.0, 9.5, 1.0);
  std::vector<Vec2> wall;
  for (double y = -1.6; y <= 1.6; y += 0.05)
    if (std::abs(y) > 0.2) wall.emplace_back(8.05, y);
  for (double x = 8.0; x <= 9.6; x += 0.05) wall.emplace_back(x, 1.05), wall.emplace_back(x, -1.05);
  paint_occupied(grid, wall);
  std::vector<Vec2> west;  // the west end given up
  for (double y = -1.5; y <= 1.5; y += 0.5) west.emplace_back(-2.0, y);
  const Config c;
  FrontierSearchBuffers buffers;
  const FrontierTarget first = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, c, west, west, buffers);
  ASSERT_FALSE(first.found);
  ASSERT_TRUE(first.real_frontier);  // help is needed for the east frontier
  EXPECT_GT(first.frontier_map.x(), 8.0);
  // Every frontier asked for once: nothing left to ask for, done.
  std::vector<Vec2> asked = west;
  asked.push_back(first.frontier_map);
  for (double y = -0.9; y <= 0.9; y += 0.3) asked.emplace_back(9.5, y);
  const FrontierTarget again = find_frontier(grid, Pose2{5.0, 0.0, 0.0}, c, west, asked, buffers);
  EXPECT_FALSE(again.found);
  EXPECT_FALSE(again.real_frontier);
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

// willow_garage_2010 (s5-global, seeds 1 and 3) ended `done` at 2.2 %: every frontier in reach had
// been given up after trips that failed on the way, and none was left to ask for. Here both ends of
// the corridor were given up that way (not looked at): the old lists say done, choose_frontier
// sets out for one once more; done once each was retried, or looked at from close by.
TEST(FrontierChoice, GivenUpOnTheWayIsRetriedOnceBeforeDone) {
  const ExploredGrid grid = corridor();
  const Config c;
  const Pose2 robot{5.0, 0.0, 0.0};
  FrontierMemory memory;
  for (double y = -1.5; y <= 1.5; y += 0.5)
    memory.given_up.emplace_back(8.0, y), memory.given_up.emplace_back(-2.0, y);
  FrontierSearchBuffers buffers;
  // What the Explorer asked before: given up for targets and for help alike -> done.
  const FrontierTarget old =
      find_frontier(grid, robot, c, memory.given_up, memory.given_up, buffers);
  ASSERT_FALSE(old.real_frontier);
  bool retry = false;
  const FrontierTarget again = choose_frontier(grid, robot, c, memory, buffers, retry);
  ASSERT_TRUE(again.found);
  EXPECT_TRUE(retry);
  EXPECT_GT(again.target_map.x(), 7.5);  // the nearer (east) end
  EXPECT_FALSE(again.path_map.empty());
  // The east end retried (and failed again): the west end next, then done.
  memory.retried.push_back(again.target_map);
  for (double y = -1.5; y <= 1.5; y += 0.5) memory.retried.emplace_back(8.0, y);
  const FrontierTarget west = choose_frontier(grid, robot, c, memory, buffers, retry);
  ASSERT_TRUE(west.found);
  EXPECT_TRUE(retry);
  EXPECT_LT(west.target_map.x(), -1.5);
  for (double y = -1.5; y <= 1.5; y += 0.5) memory.looked.emplace_back(-2.0, y);
  const FrontierTarget done = choose_frontier(grid, robot, c, memory, buffers, retry);
  EXPECT_FALSE(done.found);
  EXPECT_FALSE(done.real_frontier);
  EXPECT_FALSE(retry);
  // A fresh frontier is chosen before any retry: nothing given up, the east end, no retry.
  const FrontierTarget fresh = choose_frontier(grid, robot, c, FrontierMemory{}, buffers, retry);
  ASSERT_TRUE(fresh.found);
  EXPECT_FALSE(retry);
  EXPECT_GT(fresh.target_map.x(), 7.5);
}

// A closed room seen all round: done at once, with or without anything remembered.
TEST(FrontierChoice, AClosedRoomIsDone) {
  const ExploredGrid grid = room_with_unseen_patch(0.0);
  const Config c;
  FrontierMemory memory;
  memory.given_up.emplace_back(1.0, 1.0);
  FrontierSearchBuffers buffers;
  bool retry = true;
  const FrontierTarget t = choose_frontier(grid, Pose2{-2.0, 0.0, 0.0}, c, memory, buffers, retry);
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.real_frontier);
  EXPECT_FALSE(retry);
}

// The only frontier an unseen patch right beside the robot (nearer than frontier_min_distance_m:
// help, the straight-line fallback, as at willow's start). The approach cell is where the camera
// sees it once the robot faces it, not the cell beside it (from there it is beside or behind the
// camera, the look says nothing and the frontier was asked for and given up for good).
TEST(FrontierSearch, TheApproachCellIsWhereTheCameraSeesTheFrontier) {
  const ExploredGrid grid = room_with_unseen_patch(0.6);  // x 1.2..1.8, y -0.3..0.3
  const Config c;
  const double view_min_m = frontier_view_min_m(c);
  EXPECT_GT(view_min_m, c.camera.extrinsics.x_m);
  const Pose2 robot{1.05, 0.0, 0.0};
  const FrontierTarget t = find_frontier(grid, robot, c);
  ASSERT_FALSE(t.found);
  ASSERT_TRUE(t.real_frontier);
  ASSERT_TRUE(t.approach_found);
  const double d = (t.approach_map - t.frontier_map).norm();
  EXPECT_GE(d, view_min_m);
  EXPECT_LT(d, view_min_m + 2.0 * c.explorer.grid_cell_m);  // still the nearest such cell
}

}  // namespace
}  // namespace rb5
