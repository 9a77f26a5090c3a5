// Frontiers of the explored grid kept incrementally in the map frame (the idea of Keidar and
// Kaminka's fast frontier detection: only the cells a frame changed, and their neighbours, are
// looked at again; no whole-grid search per step), grouped into 8-connected clusters with their
// size and centroid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "explorer/explored_grid.hpp"
#include "global/zeroed_cells.hpp"

namespace rb5 {

struct FrontierCluster {
  std::size_t cells = 0;
  double size_m = 0.0;               ///< cells * cell size: about the frontier's length
  Vec2 centroid_map = Vec2::Zero();  ///< may lie off the frontier (a curved one)
  GridIndex representative;          ///< the member cell nearest the centroid
};

class FrontierMap {
 public:
  /// Brings the frontier set up to date with `grid`: only the cells in its change log and their
  /// 4-neighbours are looked at, unless the grid is new, its log overflowed or rebuild() was
  /// asked for, then the grid's touched area is searched once. Does not clear the grid's log
  /// (other consumers read it too; the owner clears it).
  void update(const ExploredGrid& grid);
  /// The next update() searches the whole touched area again (after a SLAM loop closure: the
  /// kept frontier must equal the grid's, no phantom left from before).
  void request_rebuild() { rebuild_pending_ = true; }

  bool is_frontier(const GridIndex& index) const;
  std::size_t frontier_cells() const { return cells_.size(); }
  /// The frontier cells, in no particular order.
  const std::vector<GridIndex>& cells() const { return cells_; }
  /// A frontier cell lies within `radius_m` of `p_map` (looks at the cells of that disc only).
  bool any_within(const Vec2& p_map, double radius_m) const;
  /// The 8-connected clusters of at least `min_cells` cells (recomputed over the frontier cells
  /// only, when the frontier changed since the last call or min_cells differs).
  const std::vector<FrontierCluster>& clusters(int min_cells);
  /// After clusters(): the index of the cluster holding `index`, -1 when it is in none (not a
  /// frontier cell, or its cluster is too small).
  int cluster_of(const GridIndex& index) const;
  /// Full searches done so far (the first update, overflows, requested rebuilds).
  std::size_t rebuilds() const { return rebuilds_; }

 private:
  std::size_t flat(const GridIndex& i) const {
    return static_cast<std::size_t>(i.iy) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(i.ix);
  }
  bool same_geometry(const ExploredGrid& grid) const;
  void rebuild(const ExploredGrid& grid);
  void refresh(const ExploredGrid& grid, const GridIndex& index);
  void add(const GridIndex& index);
  void remove(const GridIndex& index);

  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 0.0;
  Vec2 origin_map_ = Vec2::Zero();
  ZeroedCells<std::int32_t> slot_;   ///< per grid cell: its index in cells_ + 1, 0 = none
  std::vector<GridIndex> cells_;     ///< the frontier cells
  std::vector<std::int32_t> label_;  ///< per entry of cells_: its cluster, or -1
  std::vector<FrontierCluster> clusters_;
  std::vector<std::int32_t> stack_;  ///< flood-fill buffer
  bool rebuild_pending_ = true;
  bool clusters_dirty_ = true;
  int clusters_min_cells_ = -1;
  std::size_t rebuilds_ = 0;
};

}  // namespace rb5
