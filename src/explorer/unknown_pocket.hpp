// How much unseen space lies behind a frontier cell: the 4-connected unknown cells of the
// explored grid P next to it, counted up to a cap. A frontier that opens only onto a small
// enclosed pocket (a wedge at the inner corner of two seen walls, a cell the camera never hit
// under a table) promises almost nothing: going there, or asking a person for it, is wasted.
// Plain data in and out (P, a cell, a count); shared by the frontier search and the global
// layer's target choice.
#pragma once

#include <vector>

#include "explorer/explored_grid.hpp"

namespace rb5 {

/// Reused working memory of the pocket search (a window around the frontier cell).
struct UnknownPocketBuffers {
  std::vector<int> stamp;  ///< per window cell: the search that visited it
  std::vector<GridIndex> queue;
  int search = 0;
};

/// True when at least `min_cells` unknown cells are 4-connected to the unknown 4-neighbours of
/// `frontier`, or when that unknown region reaches past a window of 2 ceil(sqrt(min_cells))
/// cells around it or the grid's edge (open: a pocket that long is not a small wedge).
/// `min_cells` <= 0: always true. Never allocates once the buffers have grown to the window.
bool unknown_open_behind(const ExploredGrid& grid, const GridIndex& frontier, int min_cells,
                         UnknownPocketBuffers& buffers);

/// The pocket size of `explorer.frontier_min_unknown_m2` in cells of `cell_m` (0: no test).
int unknown_pocket_cells(double min_unknown_m2, double cell_m);

}  // namespace rb5
