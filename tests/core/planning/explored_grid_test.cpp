// The explored region P: ray clearing of stale occupied cells (SLAM drift copies, noise), its
// limits (never near the camera, never a cell an obstacle edge shares with a grazing ray), the
// footprint marking, the observation epochs and the boundary's frontier tolerance.
#include "explorer/explored_grid.hpp"

#include <gtest/gtest.h>

#include "synthetic_scan.hpp"

namespace rb5 {
namespace {

using test::Segment;

// A stale obstacle point, put in P by a scan of a wall segment there, then looked through.
ExploredGrid grid_with_stale_point(const Vec2& stale_map) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  const std::vector<Segment> speck = {{stale_map - Vec2(0.0, 0.02), stale_map + Vec2(0.0, 0.02)}};
  grid.mark_scan(test::make_scan(speck, Pose2{}), Pose2{});
  EXPECT_EQ(grid.at(stale_map), CellState::kOccupied);
  return grid;
}

// The far wall 2.9 m away: every ray of the view sees through the middle of the room.
const std::vector<Segment> kFarWall = {{{3.15, -5.0}, {3.15, 5.0}}};

TEST(ExploredGrid, ASeenThroughStaleObstacleIsCleared) {
  const Vec2 stale(1.85, 0.05);  // 1.6 m from the camera (0.25 m ahead of the robot centre)
  ExploredGrid grid = grid_with_stale_point(stale);
  grid.set_clearing(1.0, 0.25);
  grid.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
  EXPECT_EQ(grid.at(stale), CellState::kFree);
  EXPECT_EQ(grid.at(Vec2(3.15, 0.0)), CellState::kOccupied);  // the wall seen now stays
}

TEST(ExploredGrid, NoClearingNearTheCameraOrWhenDisabled) {
  const Vec2 near(1.0, 0.05);  // 0.75 m from the camera: under clear_from_m
  ExploredGrid a = grid_with_stale_point(near);
  a.set_clearing(1.0, 0.25);
  a.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
  EXPECT_EQ(a.at(near), CellState::kOccupied);

  const Vec2 far(1.85, 0.05);
  ExploredGrid b = grid_with_stale_point(far);  // clearing never enabled (the default)
  b.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
  EXPECT_EQ(b.at(far), CellState::kOccupied);
}

TEST(ExploredGrid, AnObstacleNextToOneSeenNowIsNotClearedByAGrazingRay) {
  // A wall corner seen earlier in the cell around (2.05, 0.35); now a wall is seen ending in
  // the next cell (y 0.42): the rays just past its end run through the corner's cell and hit
  // nothing there, yet an obstacle is seen within a cell's width of them: the corner stays.
  ExploredGrid grid = grid_with_stale_point(Vec2(2.05, 0.35));
  grid.set_clearing(1.0, 0.25);
  std::vector<Segment> now = {{{2.05, 0.42}, {2.05, 3.0}}};
  now.insert(now.end(), kFarWall.begin(), kFarWall.end());
  grid.mark_scan(test::make_scan(now, Pose2{}), Pose2{});
  EXPECT_EQ(grid.at(Vec2(2.05, 0.35)), CellState::kOccupied);
  // Farther from what is seen now, a stale point is cleared by the same scan.
  ExploredGrid other = grid_with_stale_point(Vec2(2.05, -0.25));
  other.set_clearing(1.0, 0.25);
  other.mark_scan(test::make_scan(now, Pose2{}), Pose2{});
  EXPECT_EQ(other.at(Vec2(2.05, -0.25)), CellState::kFree);
}

TEST(ExploredGrid, FootprintMarksUnknownCellsFreeAndKeepsOccupiedOnes) {
  ExploredGrid grid = grid_with_stale_point(Vec2(1.85, 0.05));
  const Pose2 pose{1.85, 0.0, 0.3};  // drift has put that cell under the robot
  grid.mark_footprint_free(pose, 0.4, 0.3);
  EXPECT_EQ(grid.at(Vec2(1.85, 0.05)), CellState::kOccupied);
  EXPECT_EQ(grid.at(pose.to_parent(Vec2(0.3, 0.2))), CellState::kFree);
  EXPECT_EQ(grid.at(pose.to_parent(Vec2(-0.3, -0.2))), CellState::kFree);
  EXPECT_EQ(grid.at(Vec2(-1.0, 0.0)), CellState::kUnknown);  // behind where it was
  grid.mark_footprint_free(Pose2{-1.0, 0.0, 0.0}, 0.4, 0.3);
  EXPECT_EQ(grid.at(Vec2(-1.0, 0.0)), CellState::kFree);
}

TEST(ExploredGrid, CellsSeenBeforeANewEpochAreStale) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  grid.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
  const GridIndex seen = *grid.index_of(Vec2(1.5, 0.0));
  EXPECT_TRUE(grid.is_current(seen));
  grid.new_epoch();
  EXPECT_FALSE(grid.is_current(seen));
  grid.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
  EXPECT_TRUE(grid.is_current(seen));
}

TEST(ExploredGrid, FrontiersCountWithinTheToleranceOutsideTheBoundaryCoverageDoesNot) {
  // V: x in [0, 2]. The robot at the origin facing +x sees free floor up to the far wall at
  // x = 3.15 m, so P's free region runs past V's edge at x = 2.
  const std::vector<Vec2> v = {{0.0, -5.0}, {2.0, -5.0}, {2.0, 5.0}, {0.0, 5.0}};
  const auto make = [&](double tolerance_m) {
    ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
    grid.set_boundary(v, tolerance_m);
    grid.mark_scan(test::make_scan(kFarWall, Pose2{}), Pose2{});
    return grid;
  };
  const ExploredGrid strict = make(0.0), tolerant = make(0.5);
  // The edge of the seen wedge 0.3 m outside V (free, unknown beside it) is a frontier only with
  // the tolerance; 0.8 m outside is beyond it.
  // The wedge's edge on the robot's left (+y): the highest free cell in the column at x.
  const auto wedge_edge = [](const ExploredGrid& g, double x) {
    const int ix = g.index_of(Vec2(x, 0.0))->ix;
    for (int iy = g.height() - 1; iy >= 0; --iy) {
      if (g.at(GridIndex{ix, iy}) == CellState::kFree) return GridIndex{ix, iy};
    }
    return GridIndex{-1, -1};
  };
  const GridIndex near = wedge_edge(strict, 2.3), far = wedge_edge(strict, 2.8);
  ASSERT_GE(near.ix, 0);
  ASSERT_GE(far.ix, 0);
  EXPECT_FALSE(strict.is_frontier(near));
  EXPECT_TRUE(tolerant.is_frontier(near));
  EXPECT_FALSE(tolerant.is_frontier(far));
  EXPECT_FALSE(tolerant.inside_boundary(near));
  EXPECT_TRUE(tolerant.inside_frontier_zone(near));
  // Coverage is of V alone, whatever the tolerance.
  EXPECT_DOUBLE_EQ(strict.boundary_coverage(), tolerant.boundary_coverage());
  EXPECT_THROW(ExploredGrid(Vec2::Zero(), 20.0, 0.1).set_boundary(v, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rb5
