// Incremental frontier upkeep and clustering (see frontier_map.hpp).
#include "global/frontier_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb5 {

namespace {
// Reserved once so that the steady-state upkeep does not allocate (a building's frontier is a
// few thousand cells; more only grows the buffers once).
constexpr std::size_t kReservedFrontierCells = std::size_t{1} << 15;
constexpr std::size_t kReservedClusters = 1024;
}  // namespace

bool FrontierMap::same_geometry(const ExploredGrid& grid) const {
  return grid.width() == width_ && grid.height() == height_ && grid.cell_m() == cell_m_ &&
         grid.origin_map() == origin_map_;
}

bool FrontierMap::is_frontier(const GridIndex& i) const {
  if (i.ix < 0 || i.iy < 0 || i.ix >= width_ || i.iy >= height_) return false;
  return slot_[flat(i)] > 0;
}

bool FrontierMap::any_within(const Vec2& p_map, double radius_m) const {
  if (width_ == 0 || !p_map.allFinite() || !(radius_m >= 0.0)) return false;
  const Vec2 q = (p_map - origin_map_) / cell_m_;
  const int r = static_cast<int>(std::ceil(radius_m / cell_m_));
  const int cx = static_cast<int>(std::floor(q.x())), cy = static_cast<int>(std::floor(q.y()));
  const double r2 = (radius_m / cell_m_) * (radius_m / cell_m_);
  for (int iy = cy - r; iy <= cy + r; ++iy) {
    for (int ix = cx - r; ix <= cx + r; ++ix) {
      const double dx = ix + 0.5 - q.x(), dy = iy + 0.5 - q.y();
      if (dx * dx + dy * dy <= r2 && is_frontier(GridIndex{ix, iy})) return true;
    }
  }
  return false;
}

void FrontierMap::add(const GridIndex& i) {
  std::int32_t& s = slot_[flat(i)];
  if (s > 0) return;
  s = static_cast<std::int32_t>(cells_.size()) + 1;
  cells_.push_back(i);
  label_.push_back(-1);
  clusters_dirty_ = true;
}

void FrontierMap::remove(const GridIndex& i) {
  std::int32_t& s = slot_[flat(i)];
  if (s == 0) return;
  // Swap with the last entry: O(1), order does not matter.
  const auto k = static_cast<std::size_t>(s - 1);
  const GridIndex last = cells_.back();
  cells_[k] = last;
  label_[k] = label_.back();
  slot_[flat(last)] = s;
  cells_.pop_back();
  label_.pop_back();
  s = 0;
  clusters_dirty_ = true;
}

void FrontierMap::refresh(const ExploredGrid& grid, const GridIndex& i) {
  if (!grid.inside_bounds(i)) return;
  if (grid.is_frontier(i)) {
    add(i);
  } else {
    remove(i);
  }
}

void FrontierMap::rebuild(const ExploredGrid& grid) {
  if (!same_geometry(grid)) {
    width_ = grid.width();
    height_ = grid.height();
    cell_m_ = grid.cell_m();
    origin_map_ = grid.origin_map();
    slot_.reset(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    cells_.reserve(kReservedFrontierCells);
    label_.reserve(kReservedFrontierCells);
    clusters_.reserve(kReservedClusters);
    stack_.reserve(kReservedFrontierCells);
  } else {
    for (const GridIndex& c : cells_) slot_[flat(c)] = 0;
  }
  cells_.clear();
  label_.clear();
  clusters_dirty_ = true;
  rebuild_pending_ = false;
  ++rebuilds_;
  if (grid.empty() || grid.touched_min().ix > grid.touched_max().ix) return;
  // Frontier cells are free cells next to unknown ones: all lie in the touched area.
  for (int iy = grid.touched_min().iy; iy <= grid.touched_max().iy; ++iy) {
    for (int ix = grid.touched_min().ix; ix <= grid.touched_max().ix; ++ix) {
      if (grid.is_frontier(GridIndex{ix, iy})) add(GridIndex{ix, iy});
    }
  }
}

void FrontierMap::update(const ExploredGrid& grid) {
  if (rebuild_pending_ || grid.changed_overflow() || !same_geometry(grid)) {
    rebuild(grid);
    return;
  }
  // A cell's frontier status depends on its own state and its 4-neighbours': a changed cell can
  // make or unmake itself and each neighbour.
  constexpr int kDx[5] = {0, 1, -1, 0, 0}, kDy[5] = {0, 0, 0, 1, -1};
  for (const GridIndex& c : grid.changed_cells()) {
    for (int n = 0; n < 5; ++n) refresh(grid, GridIndex{c.ix + kDx[n], c.iy + kDy[n]});
  }
}

const std::vector<FrontierCluster>& FrontierMap::clusters(int min_cells) {
  if (!clusters_dirty_ && min_cells == clusters_min_cells_) return clusters_;
  clusters_dirty_ = false;
  clusters_min_cells_ = min_cells;
  clusters_.clear();
  std::fill(label_.begin(), label_.end(), -1);
  constexpr std::int32_t kVisiting = -2;
  for (std::size_t seed = 0; seed < cells_.size(); ++seed) {
    if (label_[seed] != -1) continue;
    // Flood fill over 8-neighbours through slot_ (frontier cells only: O(frontier)).
    const auto first = static_cast<std::int32_t>(seed);
    stack_.clear();
    stack_.push_back(first);
    label_[seed] = kVisiting;
    const std::size_t member_begin = stack_.size() - 1;
    Vec2 sum = Vec2::Zero();
    for (std::size_t q = member_begin; q < stack_.size(); ++q) {
      const GridIndex c = cells_[static_cast<std::size_t>(stack_[q])];
      sum += Vec2(c.ix, c.iy);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const GridIndex j{c.ix + dx, c.iy + dy};
          if (!is_frontier(j)) continue;
          const std::int32_t s = slot_[flat(j)] - 1;
          if (label_[static_cast<std::size_t>(s)] != -1) continue;
          label_[static_cast<std::size_t>(s)] = kVisiting;
          stack_.push_back(s);
        }
      }
    }
    const std::size_t n = stack_.size();
    const bool kept = n >= static_cast<std::size_t>(std::max(1, min_cells));
    const auto id = kept ? static_cast<std::int32_t>(clusters_.size()) : std::int32_t{-3};
    const Vec2 mean_cell = sum / static_cast<double>(n);
    FrontierCluster cluster;
    cluster.cells = n;
    cluster.size_m = static_cast<double>(n) * cell_m_;
    cluster.centroid_map = origin_map_ + cell_m_ * (mean_cell + Vec2(0.5, 0.5));
    double best = std::numeric_limits<double>::infinity();
    for (const std::int32_t s : stack_) {
      label_[static_cast<std::size_t>(s)] = id;
      const GridIndex c = cells_[static_cast<std::size_t>(s)];
      const double d = (Vec2(c.ix, c.iy) - mean_cell).squaredNorm();
      if (d < best) best = d, cluster.representative = c;
    }
    if (kept) clusters_.push_back(cluster);
  }
  return clusters_;
}

int FrontierMap::cluster_of(const GridIndex& i) const {
  if (clusters_dirty_ || !is_frontier(i)) return -1;
  const std::int32_t l = label_[static_cast<std::size_t>(slot_[flat(i)] - 1)];
  return l >= 0 ? l : -1;
}

}  // namespace rb5
