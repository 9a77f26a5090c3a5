// Hand-drawn explored grids for the global layer's tests: rows of characters, top row first,
// '.' free, '#' occupied, anything else unknown. Cell (0, 0) is the bottom-left character; the
// grid's corner is at the map origin, cells of `cell_m`.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "explorer/explored_grid.hpp"

namespace rb5::test {

inline ExploredGrid draw_grid(const std::vector<std::string>& rows, double cell_m = 0.1,
                              int min_side_cells = 0) {
  int side = min_side_cells;
  side = std::max(side, static_cast<int>(rows.size()));
  for (const std::string& r : rows) side = std::max(side, static_cast<int>(r.size()));
  const double size_m = side * cell_m;
  ExploredGrid grid(Vec2::Constant(0.5 * size_m), size_m - 0.5 * cell_m, cell_m);
  const int h = static_cast<int>(rows.size());
  for (int row = 0; row < h; ++row) {
    const std::string& r = rows[static_cast<std::size_t>(row)];
    for (int ix = 0; ix < static_cast<int>(r.size()); ++ix) {
      const GridIndex i{ix, h - 1 - row};
      if (r[static_cast<std::size_t>(ix)] == '.') grid.set_cell(i, CellState::kFree);
      if (r[static_cast<std::size_t>(ix)] == '#') grid.set_cell(i, CellState::kOccupied);
    }
  }
  return grid;
}

/// A rectangle of cells [x0, x1] x [y0, y1] set to `state`.
inline void fill(ExploredGrid& grid, int x0, int y0, int x1, int y1, CellState state) {
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) grid.set_cell(GridIndex{ix, iy}, state);
  }
}

}  // namespace rb5::test
