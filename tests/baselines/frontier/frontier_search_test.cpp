// explore_lite's frontier search on hand-drawn grids ('.' free, '#' occupied, '?' unknown; the
// top row is printed first, cell (0, 0) is the bottom-left character).
#include "baselines/frontier/frontier_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace rb5::baselines {
namespace {

constexpr double kRes = 0.25;

FrontierSearchParams no_min_size() {
  FrontierSearchParams p;
  p.min_frontier_size_m = 0.0;
  return p;
}

std::set<std::pair<int, int>> cells_of(const CostGrid& g, const Frontier& f) {
  std::set<std::pair<int, int>> out;
  auto add = [&](const Vec2& p) {
    int ix = 0, iy = 0;
    EXPECT_TRUE(g.cell_of(p, ix, iy));
    out.insert({ix, iy});
  };
  add(f.initial_map);
  for (const Vec2& p : f.points_map) add(p);
  return out;
}

TEST(FrontierSearch, FrontierCellsAreUnknownCellsWithAFreeFourNeighbour) {
  const CostGrid g = cost_grid_from_rows({"?????",  //
                                          "?...#",  //
                                          "?...#",  //
                                          "#####"},
                                         kRes);
  const auto fs = search_frontiers(g, g.centre_of(2, 1), Vec2::Zero(), no_min_size());
  ASSERT_EQ(fs.size(), 1u);  // (0, 2) and (1, 3) touch diagonally: one cluster
  const std::set<std::pair<int, int>> expected{{0, 1}, {0, 2}, {1, 3}, {2, 3}, {3, 3}};
  EXPECT_EQ(cells_of(g, fs[0]), expected);  // not (0, 3): only a diagonal free neighbour
  EXPECT_EQ(fs[0].size, 5u);
}

TEST(FrontierSearch, ClustersAreEightConnected) {
  // (1, 2) and (2, 3) touch only at a corner; the free cells (1, 1) and (2, 2) are not
  // 4-connected, so the search reaches (1, 2) from (2, 2).
  const CostGrid g = cost_grid_from_rows({"#??#",  //
                                          "#?.#",  //
                                          "#.##",  //
                                          "####"},
                                         kRes);
  const auto fs = search_frontiers(g, g.centre_of(2, 2), Vec2::Zero(), no_min_size());
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].size, 2u);
  const std::set<std::pair<int, int>> expected{{1, 2}, {2, 3}};
  EXPECT_EQ(cells_of(g, fs[0]), expected);
}

TEST(FrontierSearch, MinFrontierSizeDropsSmallClusters) {
  const CostGrid g = cost_grid_from_rows({"??###?????",  //
                                          "#........#",  //
                                          "##########"},
                                         kRes);
  const Vec2 robot = g.centre_of(4, 1);
  const auto all = search_frontiers(g, robot, Vec2::Zero(), no_min_size());
  ASSERT_EQ(all.size(), 2u);
  FrontierSearchParams shipped;  // 0.75 m: 3 cells at 0.25 m
  const auto kept = search_frontiers(g, robot, Vec2::Zero(), shipped);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].size, 4u);  // (5..8, 2); the single cell (1, 2) is dropped
}

TEST(FrontierSearch, CostIsPotentialTimesDistanceTimesResolutionMinusGain) {
  // A frontier of 3 cells right above the robot, one of 20 cells 8 cells away below.
  const CostGrid g2 = cost_grid_from_rows({"#???##########################",  //
                                           "#.............................",  //
                                           "##########????????????????????"},
                                          kRes);
  FrontierSearchParams p;
  p.min_frontier_size_m = 0.0;
  const Vec2 robot = g2.centre_of(2, 1);
  const auto fs = search_frontiers(g2, robot, Vec2::Zero(), p);
  ASSERT_GE(fs.size(), 2u);
  for (std::size_t k = 0; k + 1 < fs.size(); ++k) EXPECT_LE(fs[k].cost, fs[k + 1].cost);
  for (const Frontier& f : fs) {
    double dmin = 1e9;
    for (const Vec2& q : f.points_map) dmin = std::min(dmin, (q - robot).norm());
    EXPECT_DOUBLE_EQ(f.min_distance, dmin);
    EXPECT_NEAR(f.cost, 3.0 * dmin * kRes - 1.0 * static_cast<double>(f.size) * kRes, 1e-12);
  }
  // The gain wins: the 20-cell frontier beats the 3-cell one next to the robot.
  EXPECT_EQ(fs[0].size, 20u);
  // With gain off, the nearer one comes first.
  p.gain_scale = 0.0;
  const auto by_distance = search_frontiers(g2, robot, Vec2::Zero(), p);
  ASSERT_GE(by_distance.size(), 2u);
  EXPECT_EQ(by_distance[0].size, 3u);
}

TEST(FrontierSearch, CentroidLeavesTheFirstCellOutAndDividesBySize) {
  const CostGrid g = cost_grid_from_rows({"#????#",  //
                                          "#....#",  //
                                          "######"},
                                         kRes, Vec2(10.0, 20.0));
  const Vec2 slam_origin(10.0, 20.0);
  const auto fs = search_frontiers(g, g.centre_of(2, 1), slam_origin, no_min_size());
  ASSERT_EQ(fs.size(), 1u);
  const Frontier& f = fs[0];
  ASSERT_EQ(f.size, 4u);
  Vec2 sum = Vec2::Zero();
  for (const Vec2& q : f.points_map) sum += q - slam_origin;
  const Vec2 expected = sum / 4.0 + slam_origin;
  EXPECT_NEAR((f.centroid_map - expected).norm(), 0.0, 1e-12);
  // ... which is not the cells' mean: pulled towards the SLAM map origin.
  const Vec2 mean = (sum + (f.initial_map - slam_origin)) / 4.0 + slam_origin;
  EXPECT_GT((f.centroid_map - mean).norm(), 0.05);
  EXPECT_LT((f.centroid_map - slam_origin).norm(), (mean - slam_origin).norm());
}

TEST(FrontierSearch, RobotOffTheGridFindsNothing) {
  const CostGrid g = cost_grid_from_rows({"???", "?.?", "???"}, kRes);
  EXPECT_TRUE(search_frontiers(g, Vec2(-5.0, 0.0), Vec2::Zero(), no_min_size()).empty());
}

}  // namespace
}  // namespace rb5::baselines
