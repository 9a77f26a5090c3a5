// The unseen space behind a frontier cell on hand-drawn grids: an enclosed small pocket is
// closed, a large one or one that runs out of the window is open, the rule off is always open.
#include "explorer/unknown_pocket.hpp"

#include <gtest/gtest.h>

namespace rb5 {
namespace {

// A 6 m x 6 m grid of 0.1 m cells with its corner at the origin, every cell free.
ExploredGrid free_grid() {
  ExploredGrid grid(Vec2(3.0, 3.0), 5.95, 0.1);
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix) grid.set_cell({ix, iy}, CellState::kFree);
  return grid;
}

void fill(ExploredGrid& grid, int x0, int y0, int x1, int y1, CellState state) {
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) grid.set_cell({ix, iy}, state);
}

TEST(UnknownPocket, AnEnclosedSmallPocketIsClosedALargeOneOpen) {
  ExploredGrid grid = free_grid();
  fill(grid, 20, 20, 24, 24, CellState::kUnknown);  // 25 cells
  UnknownPocketBuffers b;
  const GridIndex beside{19, 22};  // a frontier cell west of it
  ASSERT_TRUE(grid.is_frontier(beside));
  EXPECT_FALSE(unknown_open_behind(grid, beside, 26, b));
  EXPECT_TRUE(unknown_open_behind(grid, beside, 25, b));  // exactly enough
  EXPECT_TRUE(unknown_open_behind(grid, beside, 0, b));   // the rule off
  // The same cell again (stamps of the previous search do not hide cells).
  EXPECT_FALSE(unknown_open_behind(grid, beside, 26, b));
}

TEST(UnknownPocket, AThinUnseenStripLeavingTheWindowIsOpen) {
  ExploredGrid grid = free_grid();
  fill(grid, 5, 30, 55, 30, CellState::kUnknown);  // 51 cells in a line, 5 m long
  UnknownPocketBuffers b;
  // 100 cells wanted: the strip holds fewer, but runs out of the window (2 * 10 cells).
  EXPECT_TRUE(unknown_open_behind(grid, GridIndex{30, 29}, 100, b));
  // A short strip inside the window is closed.
  ExploredGrid short_strip = free_grid();
  fill(short_strip, 28, 30, 32, 30, CellState::kUnknown);
  EXPECT_FALSE(unknown_open_behind(short_strip, GridIndex{30, 29}, 100, b));
}

TEST(UnknownPocket, WallsCloseAPocketAndTheGridEdgeOpensIt) {
  ExploredGrid grid = free_grid();
  // A wedge in the corner between two walls (occupied row y = 40, column x = 40).
  fill(grid, 40, 30, 40, 40, CellState::kOccupied);
  fill(grid, 30, 40, 40, 40, CellState::kOccupied);
  fill(grid, 37, 37, 39, 39, CellState::kUnknown);  // 9 cells
  fill(grid, 41, 41, 59, 59, CellState::kUnknown);  // beyond the walls: outside, large
  UnknownPocketBuffers b;
  EXPECT_FALSE(unknown_open_behind(grid, GridIndex{36, 38}, 20, b));
  // A pocket at the grid's edge continues beyond it: open.
  ExploredGrid edge = free_grid();
  fill(edge, 0, 10, 1, 11, CellState::kUnknown);
  EXPECT_TRUE(unknown_open_behind(edge, GridIndex{2, 10}, 20, b));
  EXPECT_EQ(unknown_pocket_cells(0.5, 0.1), 50);
  EXPECT_EQ(unknown_pocket_cells(0.0, 0.1), 0);
}

}  // namespace
}  // namespace rb5
