// FrontierMap: the incremental upkeep equals a brute-force recomputation, clusters split and
// merge, a rebuild after a loop closure leaves no phantom frontier.
#include "global/frontier_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "grid_drawing.hpp"

namespace rb5 {
namespace {

using Cells = std::set<std::pair<int, int>>;

Cells brute_force_frontier(const ExploredGrid& grid) {
  Cells cells;
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      if (grid.is_frontier(GridIndex{ix, iy})) cells.emplace(ix, iy);
    }
  }
  return cells;
}

Cells kept_frontier(const FrontierMap& map) {
  Cells cells;
  for (const GridIndex& c : map.cells()) cells.emplace(c.ix, c.iy);
  return cells;
}

// Sorted sizes of the 8-connected components of `cells`, by a separate flood fill.
std::vector<std::size_t> brute_force_cluster_sizes(const Cells& cells, std::size_t min_cells) {
  std::vector<std::size_t> sizes;
  Cells left = cells;
  while (!left.empty()) {
    std::vector<std::pair<int, int>> todo{*left.begin()};
    left.erase(left.begin());
    std::size_t n = 0;
    while (!todo.empty()) {
      const auto [x, y] = todo.back();
      todo.pop_back();
      ++n;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = left.find({x + dx, y + dy});
          if (it == left.end()) continue;
          todo.push_back(*it);
          left.erase(it);
        }
      }
    }
    if (n >= min_cells) sizes.push_back(n);
  }
  std::sort(sizes.begin(), sizes.end());
  return sizes;
}

std::vector<std::size_t> cluster_sizes(FrontierMap& map, int min_cells) {
  std::vector<std::size_t> sizes;
  for (const FrontierCluster& c : map.clusters(min_cells)) sizes.push_back(c.cells);
  std::sort(sizes.begin(), sizes.end());
  return sizes;
}

TEST(FrontierMap, RandomMarkSequencesEqualBruteForce) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    ExploredGrid grid = test::draw_grid({}, 0.1, 48);
    FrontierMap map;
    std::uniform_int_distribution<int> xy(0, 47), size(0, 6), kind(0, 9);
    for (int frame = 0; frame < 60; ++frame) {
      // A frame: a few blobs of free space (most of them), walls, a cell cleared back to free.
      const int blobs = 1 + size(rng) % 4;
      for (int b = 0; b < blobs; ++b) {
        const int x0 = xy(rng), y0 = xy(rng), w = size(rng), h = size(rng);
        const int k = kind(rng);
        const CellState s =
            k < 7 ? CellState::kFree : (k < 9 ? CellState::kOccupied : CellState::kUnknown);
        test::fill(grid, x0, y0, std::min(47, x0 + w), std::min(47, y0 + h), s);
      }
      map.update(grid);
      grid.clear_changed();
      ASSERT_EQ(kept_frontier(map), brute_force_frontier(grid))
          << "trial " << trial << " frame " << frame;
      const Cells truth = brute_force_frontier(grid);
      ASSERT_EQ(cluster_sizes(map, 3), brute_force_cluster_sizes(truth, 3))
          << "trial " << trial << " frame " << frame;
    }
    EXPECT_EQ(map.rebuilds(), 1U) << "only the first update searches the whole grid";
  }
}

TEST(FrontierMap, ScanMarkingIsFollowedToo) {
  // mark_footprint_free logs its cells like set_cell does.
  ExploredGrid grid = test::draw_grid({}, 0.1, 60);
  FrontierMap map;
  for (int k = 0; k < 20; ++k) {
    grid.mark_footprint_free(Pose2{1.0 + 0.2 * k, 3.0, 0.3 * k}, 0.5, 0.4);
    map.update(grid);
    grid.clear_changed();
    ASSERT_EQ(kept_frontier(map), brute_force_frontier(grid)) << "step " << k;
  }
  EXPECT_GT(map.frontier_cells(), 0U);
}

TEST(FrontierMap, ClusterSplitsAndMerges) {
  // A free strip under unknown space: its top row is one frontier cluster 20 cells long.
  ExploredGrid grid = test::draw_grid({
      "                        ",
      "  ....................  ",
      "  ....................  ",
      "  ....................  ",
  });
  FrontierMap map;
  map.update(grid);
  grid.clear_changed();
  // The strip's outline: top row 20, the side columns, the bottom row are all next to unknown.
  ASSERT_EQ(map.clusters(1).size(), 1U);
  // A pillar seen in the middle of the top row splits the frontier into two.
  grid.set_cell(GridIndex{12, 2}, CellState::kOccupied);
  grid.set_cell(GridIndex{12, 1}, CellState::kOccupied);
  grid.set_cell(GridIndex{12, 0}, CellState::kOccupied);
  map.update(grid);
  grid.clear_changed();
  EXPECT_EQ(map.clusters(1).size(), 2U);
  const auto a = map.cluster_of(GridIndex{5, 2}), b = map.cluster_of(GridIndex{18, 2});
  EXPECT_GE(a, 0);
  EXPECT_GE(b, 0);
  EXPECT_NE(a, b);
  // Cleared again (a noise return): they merge.
  for (int iy = 0; iy <= 2; ++iy) grid.set_cell(GridIndex{12, iy}, CellState::kFree);
  map.update(grid);
  grid.clear_changed();
  EXPECT_EQ(map.clusters(1).size(), 1U);
  EXPECT_EQ(map.cluster_of(GridIndex{5, 2}), map.cluster_of(GridIndex{18, 2}));
  // Centroid and size: the cluster's cells and their mean.
  const FrontierCluster& c = map.clusters(1).front();
  EXPECT_EQ(c.cells, map.frontier_cells());
  EXPECT_NEAR(c.size_m, 0.1 * static_cast<double>(c.cells), 1e-12);
  EXPECT_TRUE(map.is_frontier(c.representative));
}

TEST(FrontierMap, SmallClustersAreLeftOut) {
  ExploredGrid grid = test::draw_grid({
      "            ",
      "  ..     .  ",
      "  ..        ",
      "            ",
  });
  FrontierMap map;
  map.update(grid);
  EXPECT_EQ(map.frontier_cells(), 5U);
  EXPECT_EQ(map.clusters(1).size(), 2U);
  ASSERT_EQ(map.clusters(2).size(), 1U);
  EXPECT_EQ(map.clusters(2).front().cells, 4U);
  EXPECT_EQ(map.cluster_of(GridIndex{9, 2}), -1) << "the lone cell is in no kept cluster";
}

TEST(FrontierMap, RebuildAfterLoopClosureLeavesNoPhantom) {
  ExploredGrid grid = test::draw_grid({}, 0.1, 40);
  FrontierMap map;
  test::fill(grid, 5, 5, 20, 20, CellState::kFree);
  map.update(grid);
  grid.clear_changed();
  // Changes the frontier map never saw (a consumer that cleared the log first): stale cells.
  test::fill(grid, 21, 5, 30, 20, CellState::kFree);
  grid.clear_changed();
  map.update(grid);
  ASSERT_NE(kept_frontier(map), brute_force_frontier(grid)) << "the test must create a phantom";
  map.request_rebuild();  // what the explorer does on a loop closure
  map.update(grid);
  EXPECT_EQ(kept_frontier(map), brute_force_frontier(grid));
  EXPECT_EQ(map.rebuilds(), 2U);
}

TEST(FrontierMap, BoundaryChangeRebuilds) {
  ExploredGrid grid = test::draw_grid({}, 0.1, 40);
  FrontierMap map;
  test::fill(grid, 5, 5, 30, 30, CellState::kFree);
  map.update(grid);
  grid.clear_changed();
  // A boundary moves the frontier zone without changing any cell: the log says overflow.
  grid.set_boundary({{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}});
  map.update(grid);
  grid.clear_changed();
  EXPECT_EQ(kept_frontier(map), brute_force_frontier(grid));
  EXPECT_EQ(map.rebuilds(), 2U);
}

}  // namespace
}  // namespace rb5

namespace rb5 {
namespace {

TEST(FrontierMap, AnyWithinLooksAtTheDiscOnly) {
  // A seen room with one unseen cell at (20, 20): frontier cells around it only.
  ExploredGrid grid = test::draw_grid({}, 0.1, 40);
  test::fill(grid, 0, 0, 39, 39, CellState::kFree);
  grid.set_cell(GridIndex{20, 20}, CellState::kUnknown);
  FrontierMap map;
  map.update(grid);
  EXPECT_TRUE(map.any_within(Vec2(2.05, 2.05), 0.15));
  EXPECT_TRUE(map.any_within(Vec2(2.55, 2.05), 0.45));
  EXPECT_FALSE(map.any_within(Vec2(2.55, 2.05), 0.35));
  EXPECT_FALSE(map.any_within(Vec2(0.5, 0.5), 1.0));
}

}  // namespace
}  // namespace rb5
