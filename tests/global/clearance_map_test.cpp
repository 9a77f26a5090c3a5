// ClearanceMap: windowed updates equal a brute-force capped distance after random changes.
#include "global/clearance_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "grid_drawing.hpp"

namespace rb5 {
namespace {

double brute_force_clearance(const ExploredGrid& grid, const GridIndex& i, double cap_m) {
  // Every occupied cell within the cap (a square around the cell), nearest centre.
  double best = cap_m;
  const int r = static_cast<int>(std::ceil(cap_m / grid.cell_m()));
  for (int iy = i.iy - r; iy <= i.iy + r; ++iy) {
    for (int ix = i.ix - r; ix <= i.ix + r; ++ix) {
      const GridIndex j{ix, iy};
      if (!grid.inside_bounds(j) || grid.at(j) != CellState::kOccupied) continue;
      best = std::min(best, grid.cell_m() * std::hypot(ix - i.ix, iy - i.iy));
    }
  }
  return best;
}

void expect_exact(const ExploredGrid& grid, const ClearanceMap& map, const char* when) {
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const GridIndex i{ix, iy};
      ASSERT_NEAR(map.clearance_m(i), brute_force_clearance(grid, i, map.cap_m()), 1e-5)
          << when << " at (" << ix << ", " << iy << ")";
    }
  }
}

TEST(ClearanceMap, RandomOccupancyChangesEqualBruteForce) {
  std::mt19937 rng(3);
  ExploredGrid grid = test::draw_grid({}, 0.1, 50);
  ClearanceMap map(0.6);
  std::uniform_int_distribution<int> xy(0, 49), len(0, 5), kind(0, 3);
  for (int frame = 0; frame < 40; ++frame) {
    for (int k = 0; k < 3; ++k) {
      const int x = xy(rng), y = xy(rng);
      const CellState s = kind(rng) == 0 ? CellState::kFree : CellState::kOccupied;
      test::fill(grid, x, y, std::min(49, x + len(rng)), std::min(49, y + len(rng) / 3), s);
    }
    map.update(grid);
    grid.clear_changed();
    expect_exact(grid, map, "after a frame");
    if (HasFatalFailure()) return;
  }
}

TEST(ClearanceMap, FreeCellsAloneRecomputeNothing) {
  ExploredGrid grid = test::draw_grid({"#....", "....."}, 0.1, 30);
  ClearanceMap map(0.5);
  map.update(grid);
  grid.clear_changed();
  test::fill(grid, 10, 10, 20, 20, CellState::kFree);
  map.update(grid);
  EXPECT_EQ(map.last_window_cells(), 0U);
  expect_exact(grid, map, "after free cells");
}

TEST(ClearanceMap, RejectsABadCap) {
  EXPECT_THROW(ClearanceMap(0.0), std::invalid_argument);
  EXPECT_THROW(ClearanceMap(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace rb5
