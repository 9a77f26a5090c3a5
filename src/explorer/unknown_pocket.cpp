// The unseen space behind a frontier cell (see unknown_pocket.hpp).
#include "explorer/unknown_pocket.hpp"

#include <cmath>
#include <cstddef>

namespace rb5 {

int unknown_pocket_cells(double min_unknown_m2, double cell_m) {
  if (!(min_unknown_m2 > 0.0) || !(cell_m > 0.0)) return 0;
  return static_cast<int>(std::ceil(min_unknown_m2 / (cell_m * cell_m)));
}

bool unknown_open_behind(const ExploredGrid& grid, const GridIndex& frontier, int min_cells,
                         UnknownPocketBuffers& b) {
  if (min_cells <= 0) return true;
  // The window: a pocket that reaches its edge is long, not a wedge (open).
  const int r = 2 * static_cast<int>(std::ceil(std::sqrt(static_cast<double>(min_cells))));
  const int side = 2 * r + 1;
  const auto n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  if (b.stamp.size() != n) {
    b.stamp.assign(n, 0);
    b.search = 0;
  }
  if (++b.search == 0) {  // wrapped: start the stamps afresh
    b.stamp.assign(n, 0);
    b.search = 1;
  }
  b.queue.clear();
  int count = 0;
  bool open = false;
  // Marks (ix, iy) when it is an unknown cell not yet seen by this search; false = the window's
  // or the grid's edge was reached (open).
  const auto visit = [&](int ix, int iy) {
    const int wx = ix - frontier.ix + r, wy = iy - frontier.iy + r;
    const GridIndex j{ix, iy};
    if (wx < 0 || wy < 0 || wx >= side || wy >= side || !grid.inside_bounds(j)) {
      open = true;
      return;
    }
    int& s = b.stamp[static_cast<std::size_t>(wy) * static_cast<std::size_t>(side) +
                     static_cast<std::size_t>(wx)];
    if (s == b.search || grid.at(j) != CellState::kUnknown) return;
    s = b.search;
    ++count;
    b.queue.push_back(j);
  };
  constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) visit(frontier.ix + kDx[k], frontier.iy + kDy[k]);
  for (std::size_t q = 0; q < b.queue.size() && !open && count < min_cells; ++q) {
    const GridIndex c = b.queue[q];
    for (int k = 0; k < 4; ++k) visit(c.ix + kDx[k], c.iy + kDy[k]);
  }
  return open || count >= min_cells;
}

}  // namespace rb5
