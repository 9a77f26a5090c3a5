// TravelCostField: the global path keeps the robot's footprint clear (a gap narrower than the
// robot is refused), runs down the middle of a corridor, and costs the way round a wall.
#include "global/travel_cost_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "grid_drawing.hpp"

namespace rb5 {
namespace {

// A room 6 m x 3 m split by a wall at x = 3 m with a gap of `gap_cells` (0.1 m cells) in it.
ExploredGrid room_with_gap(int gap_cells) {
  ExploredGrid grid = test::draw_grid({}, 0.1, 64);
  test::fill(grid, 0, 0, 61, 31, CellState::kOccupied);
  test::fill(grid, 1, 1, 60, 30, CellState::kFree);
  const int gap_lo = 16 - gap_cells / 2;
  for (int iy = 1; iy <= 30; ++iy) {
    if (iy < gap_lo || iy >= gap_lo + gap_cells)
      grid.set_cell(GridIndex{30, iy}, CellState::kOccupied);
  }
  return grid;
}

TravelCostParams robot_params() {
  TravelCostParams p;
  p.min_clearance_m = 0.381 + 0.1;  // half the 0.762 m width plus the default margin
  return p;
}

TEST(TravelCostField, GapNarrowerThanTheRobotIsRefused) {
  const Vec2 start(1.0, 1.6), goal(5.0, 1.6);
  for (const int gap_cells : {6, 7}) {  // 0.6 m and 0.7 m: narrower than the 0.762 m robot
    ExploredGrid grid = room_with_gap(gap_cells);
    ClearanceMap clearance(1.2);
    clearance.update(grid);
    TravelCostField field;
    ASSERT_TRUE(field.begin(grid, clearance, start, robot_params()));
    field.run_to_end();
    std::vector<Vec2> path;
    EXPECT_FALSE(field.path_to(*grid.index_of(goal), path)) << "gap of " << gap_cells << " cells";
    EXPECT_FALSE(field.reached(*grid.index_of(goal)));
  }
  // 1.2 m: the robot (0.76 m) fits with its margin; every path cell keeps the clearance.
  ExploredGrid grid = room_with_gap(12);
  ClearanceMap clearance(1.2);
  clearance.update(grid);
  TravelCostField field;
  ASSERT_TRUE(field.begin(grid, clearance, start, robot_params()));
  field.run_to_end();
  std::vector<Vec2> path;
  ASSERT_TRUE(field.path_to(*grid.index_of(goal), path));
  EXPECT_EQ(grid.index_of(path.front()), grid.index_of(start));
  EXPECT_EQ(grid.index_of(path.back()), grid.index_of(goal));
  for (const Vec2& p : path) {
    const GridIndex i = *grid.index_of(p);
    if ((p - start).norm() <= robot_params().start_free_radius_m) continue;
    EXPECT_GE(clearance.clearance_m(i), robot_params().min_clearance_m) << p.transpose();
    EXPECT_EQ(grid.at(i), CellState::kFree);
  }
}

TEST(TravelCostField, PathRunsDownTheMiddleOfACorridor) {
  // A corridor 2.4 m wide, 6 m long; start and goal near its lower wall.
  ExploredGrid grid = test::draw_grid({}, 0.1, 64);
  test::fill(grid, 0, 0, 63, 25, CellState::kOccupied);
  test::fill(grid, 0, 1, 63, 24, CellState::kFree);
  ClearanceMap clearance(1.5);
  clearance.update(grid);
  TravelCostParams params = robot_params();
  TravelCostField field;
  ASSERT_TRUE(field.begin(grid, clearance, Vec2(0.5, 0.65), params));
  field.run_to_end();
  std::vector<Vec2> path;
  ASSERT_TRUE(field.path_to(*grid.index_of(Vec2(5.8, 0.65)), path));
  double max_y = 0.0;
  for (const Vec2& p : path) max_y = std::max(max_y, p.y());
  EXPECT_GT(max_y, 1.0) << "the path moves away from the wall towards the middle (y = 1.25)";
  // Without the preference it hugs the wall (the shortest way).
  params.centre_weight = 0.0;
  ASSERT_TRUE(field.begin(grid, clearance, Vec2(0.5, 0.65), params));
  field.run_to_end();
  ASSERT_TRUE(field.path_to(*grid.index_of(Vec2(5.8, 0.65)), path));
  double max_y_plain = 0.0;
  for (const Vec2& p : path) max_y_plain = std::max(max_y_plain, p.y());
  EXPECT_LT(max_y_plain, 0.8);
}

TEST(TravelCostField, CostFollowsThePathNotTheStraightLine) {
  // A wall between start and goal, open at its far end: the cost is the way round.
  ExploredGrid grid = test::draw_grid({}, 0.1, 64);
  test::fill(grid, 0, 0, 63, 63, CellState::kFree);
  test::fill(grid, 30, 0, 31, 50, CellState::kOccupied);
  ClearanceMap clearance(1.0);
  clearance.update(grid);
  TravelCostParams params = robot_params();
  params.centre_weight = 0.0;
  TravelCostField field;
  ASSERT_TRUE(field.begin(grid, clearance, Vec2(2.5, 1.0), params));
  field.run_to_end();
  const double cost = field.cost(*grid.index_of(Vec2(3.6, 1.0)));
  EXPECT_GT(cost, 2.0 * (5.1 - 1.0)) << "up to y = 5.1 + clearance and back down";
  EXPECT_LT(cost, 12.0);
}

TEST(TravelCostField, StartOnAnOccupiedCellReachesNothing) {
  ExploredGrid grid = test::draw_grid({"#."}, 0.1, 10);
  ClearanceMap clearance(1.0);
  clearance.update(grid);
  TravelCostField field;
  EXPECT_FALSE(field.begin(grid, clearance, Vec2(0.05, 0.05), robot_params()));
  GridIndex c;
  double cost = 0.0;
  EXPECT_FALSE(field.next(c, cost));
}

// Where the robot got stuck and needed help is routed round while there is another way: two
// 1.2 m gaps in a wall; the lower one is shorter, unless it is a remembered stuck place.
TEST(TravelCostField, AStuckPlaceIsRoutedRound) {
  ExploredGrid grid = test::draw_grid({}, 0.1, 64);
  test::fill(grid, 0, 0, 61, 31, CellState::kOccupied);
  test::fill(grid, 1, 1, 60, 30, CellState::kFree);
  for (int iy = 1; iy <= 30; ++iy) {
    if (iy == 1 || (iy >= 14 && iy <= 17) || iy == 30) {
      grid.set_cell(GridIndex{30, iy}, CellState::kOccupied);
    }
  }
  ClearanceMap clearance(1.2);
  clearance.update(grid);
  const Vec2 start(1.0, 0.8), goal(5.0, 0.8);
  const auto highest_y = [&](const TravelCostParams& params) {
    TravelCostField field;
    EXPECT_TRUE(field.begin(grid, clearance, start, params));
    field.run_to_end();
    std::vector<Vec2> path;
    EXPECT_TRUE(field.path_to(*grid.index_of(goal), path));
    double y = 0.0;
    for (const Vec2& p : path) y = std::max(y, p.y());
    return y;
  };
  TravelCostParams params = robot_params();
  EXPECT_LT(highest_y(params), 1.5) << "through the lower gap";
  params.avoid_map = {{Vec2(3.05, 0.8), 20.0}};
  params.avoid_radius_m = 1.0;
  EXPECT_GT(highest_y(params), 1.8) << "round by the upper gap";
  // With the place weighed as nothing, the short way again.
  params.avoid_map = {{Vec2(3.05, 0.8), 0.0}};
  EXPECT_LT(highest_y(params), 1.5);
}

}  // namespace
}  // namespace rb5
