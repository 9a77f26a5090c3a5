#include "baselines/frontier/cost_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rb5::baselines {

bool CostGrid::cell_of(const Vec2& p_map, int& ix, int& iy) const {
  const Vec2 q = (p_map - origin_map) / resolution_m;
  if (!q.allFinite()) return false;
  const double fx = std::floor(q.x()), fy = std::floor(q.y());
  if (fx < 0.0 || fy < 0.0 || fx >= width || fy >= height) return false;
  ix = static_cast<int>(fx);
  iy = static_cast<int>(fy);
  return true;
}

CostGrid cost_grid_from(const ExploredGrid& grid, const Vec2& robot_map, int margin_cells) {
  CostGrid out;
  out.resolution_m = grid.cell_m();
  GridIndex lo0 = grid.touched_min(), hi0 = grid.touched_max();
  if (grid.empty() || lo0.ix > hi0.ix || lo0.iy > hi0.iy) return out;
  if (const auto r = grid.index_of(robot_map)) {
    lo0 = {std::min(lo0.ix, r->ix), std::min(lo0.iy, r->iy)};
    hi0 = {std::max(hi0.ix, r->ix), std::max(hi0.iy, r->iy)};
  }
  const GridIndex lo{std::max(0, lo0.ix - margin_cells), std::max(0, lo0.iy - margin_cells)};
  const GridIndex hi{std::min(grid.width() - 1, hi0.ix + margin_cells),
                     std::min(grid.height() - 1, hi0.iy + margin_cells)};
  out.width = hi.ix - lo.ix + 1;
  out.height = hi.iy - lo.iy + 1;
  out.origin_map = grid.origin_map() + grid.cell_m() * Vec2(lo.ix, lo.iy);
  out.cost.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height),
                  kNoInformation);
  for (int iy = 0; iy < out.height; ++iy) {
    for (int ix = 0; ix < out.width; ++ix) {
      const CellState s = grid.at(GridIndex{lo.ix + ix, lo.iy + iy});
      if (s == CellState::kFree) out.cost[out.index(ix, iy)] = kFreeSpace;
      if (s == CellState::kOccupied) out.cost[out.index(ix, iy)] = kLethal;
    }
  }
  return out;
}

CostGrid cost_grid_from_rows(const std::vector<const char*>& rows, double resolution_m,
                             const Vec2& origin_map) {
  CostGrid out;
  out.resolution_m = resolution_m;
  out.origin_map = origin_map;
  out.height = static_cast<int>(rows.size());
  out.width = rows.empty() ? 0 : static_cast<int>(std::strlen(rows.front()));
  out.cost.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height),
                  kNoInformation);
  for (int r = 0; r < out.height; ++r) {
    if (static_cast<int>(std::strlen(rows[static_cast<std::size_t>(r)])) != out.width) {
      throw std::invalid_argument("cost_grid_from_rows: row " + std::to_string(r) +
                                  " has a different length than row 0");
    }
    const int iy = out.height - 1 - r;
    for (int ix = 0; ix < out.width; ++ix) {
      const char c = rows[static_cast<std::size_t>(r)][ix];
      if (c == '.') out.cost[out.index(ix, iy)] = kFreeSpace;
      if (c == '#') out.cost[out.index(ix, iy)] = kLethal;
    }
  }
  return out;
}

}  // namespace rb5::baselines
