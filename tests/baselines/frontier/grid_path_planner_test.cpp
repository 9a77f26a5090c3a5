// The navfn-like grid planner under the frontier baseline keeps the inflated footprint clear.
#include "baselines/frontier/grid_path_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace rb5::baselines {
namespace {

// 6 m x 4 m free room at 0.1 m, a wall across x = 3 m with a 0.5 m gap (narrower than the
// 0.762 m robot) at y = 0.5-1.0 m and a 1.1 m gap at y = 2.5-3.6 m.
CostGrid room_with_wall() {
  CostGrid g;
  g.width = 60;
  g.height = 40;
  g.resolution_m = 0.1;
  g.cost.assign(static_cast<std::size_t>(g.width * g.height), kFreeSpace);
  for (int iy = 0; iy < g.height; ++iy) {
    const bool narrow_gap = iy >= 5 && iy < 10, wide_gap = iy >= 25 && iy < 36;
    if (!narrow_gap && !wide_gap) g.cost[g.index(30, iy)] = kLethal;
  }
  return g;
}

double clearance_to_occupied(const CostGrid& g, const Vec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (g.cost[g.index(ix, iy)] == kLethal) d = std::min(d, (g.centre_of(ix, iy) - p).norm());
    }
  }
  return d;
}

TEST(GridPathPlanner, PathKeepsTheInscribedRadiusFromObstacles) {
  const CostGrid g = room_with_wall();
  GridPathParams params;
  const GridPath path =
      plan_grid_path(inflate(g, params), Vec2(1.0, 0.75), Vec2(5.0, 0.75), params);
  ASSERT_TRUE(path.found);
  ASSERT_GE(path.waypoints_map.size(), 40u);
  bool crossed_wide_gap = false;
  for (const Vec2& p : path.waypoints_map) {
    EXPECT_GT(clearance_to_occupied(g, p), params.inscribed_radius_m) << p.transpose();
    if (std::abs(p.x() - 3.05) < 0.06) crossed_wide_gap = p.y() > 2.5 && p.y() < 3.6;
  }
  EXPECT_TRUE(crossed_wide_gap);  // not the 0.5 m gap straight ahead
}

TEST(GridPathPlanner, NoPathWhenOnlyTheNarrowGapIsOpen) {
  CostGrid g = room_with_wall();
  for (int iy = 25; iy < 36; ++iy) g.cost[g.index(30, iy)] = kLethal;
  GridPathParams params;
  EXPECT_FALSE(plan_grid_path(inflate(g, params), Vec2(1.0, 0.75), Vec2(5.0, 0.75), params).found);
  // A robot half as wide passes.
  params.inscribed_radius_m = 0.2;
  EXPECT_TRUE(plan_grid_path(inflate(g, params), Vec2(1.0, 0.75), Vec2(5.0, 0.75), params).found);
}

TEST(GridPathPlanner, GoalInTheInflatedZoneIsNoPlan) {
  const CostGrid g = room_with_wall();
  GridPathParams params;
  EXPECT_FALSE(plan_grid_path(inflate(g, params), Vec2(1.0, 0.75), Vec2(2.8, 2.0), params).found);
}

TEST(GridPathPlanner, UnknownIsPassableOnlyWhenAllowed) {
  CostGrid g = room_with_wall();
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 35; ix < g.width; ++ix) g.cost[g.index(ix, iy)] = kNoInformation;
  }
  GridPathParams params;
  const CostGrid inflated = inflate(g, params);
  EXPECT_TRUE(plan_grid_path(inflated, Vec2(1.0, 0.75), Vec2(5.0, 3.0), params).found);
  params.allow_unknown = false;
  EXPECT_FALSE(plan_grid_path(inflated, Vec2(1.0, 0.75), Vec2(5.0, 3.0), params).found);
}

TEST(GridPathPlanner, InflationDecaysFromInscribedToInflationRadius) {
  CostGrid g;
  g.width = g.height = 31;
  g.resolution_m = 0.05;
  g.cost.assign(31 * 31, kFreeSpace);
  g.cost[g.index(15, 15)] = kLethal;
  GridPathParams params;
  const CostGrid in = inflate(g, params);
  EXPECT_EQ(in.cost[in.index(15, 15)], kLethal);
  EXPECT_EQ(in.cost[in.index(22, 15)], 253);  // 0.35 m <= inscribed 0.381 m
  EXPECT_EQ(in.cost[in.index(25, 15)],        // 0.50 m: costmap_2d's exponential decay
            static_cast<std::uint8_t>(252.0 * std::exp(-10.0 * (0.5 - 0.381))));
  EXPECT_EQ(in.cost[in.index(27, 15)], 0);  // 0.60 m: beyond the 0.55 m inflation radius
  GridPathParams bad;
  bad.inflation_radius_m = 0.1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

// costmap_2d's InflationLayer order as inflate() implemented it before its speed-up (bit vectors,
// a cell-by-cell scan for the lethal cells): the oracle the faster code must equal.
CostGrid plain_inflate(const CostGrid& grid, const GridPathParams& params) {
  CostGrid out = grid;
  if (grid.cost.empty()) return out;
  const int r = static_cast<int>(std::ceil(params.inflation_radius_m / grid.resolution_m));
  const int r2_max = r * r;
  std::vector<std::uint8_t> cost_at(static_cast<std::size_t>(r2_max) + 1, 0);
  std::vector<bool> within(cost_at.size(), false);
  for (int d2 = 0; d2 <= r2_max; ++d2) {
    const double d = grid.resolution_m * std::sqrt(static_cast<double>(d2));
    if (d > params.inflation_radius_m) continue;
    within[static_cast<std::size_t>(d2)] = true;
    cost_at[static_cast<std::size_t>(d2)] =
        d <= params.inscribed_radius_m
            ? 253
            : static_cast<std::uint8_t>(
                  252.0 * std::exp(-params.cost_scaling_factor * (d - params.inscribed_radius_m)));
  }
  struct Item {
    int ix, iy, sx, sy;
  };
  std::vector<std::vector<Item>> buckets(cost_at.size());
  std::vector<bool> done(grid.cost.size(), false);
  for (int iy = 0; iy < grid.height; ++iy) {
    for (int ix = 0; ix < grid.width; ++ix) {
      if (grid.cost[grid.index(ix, iy)] == kLethal) buckets[0].push_back({ix, iy, ix, iy});
    }
  }
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    for (std::size_t k = 0; k < buckets[b].size(); ++k) {
      const Item it = buckets[b][k];
      const std::size_t i = grid.index(it.ix, it.iy);
      if (done[i]) continue;
      done[i] = true;
      std::uint8_t& m = out.cost[i];
      const std::uint8_t c = cost_at[b];
      if (m != kLethal) {
        if (m == kNoInformation) {
          if (c >= 253) m = c;
        } else {
          m = std::max(m, c);
        }
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = it.ix + dx, ny = it.iy + dy;
          if ((dx == 0 && dy == 0) || !grid.contains(nx, ny) || done[grid.index(nx, ny)]) continue;
          const int d2 = (nx - it.sx) * (nx - it.sx) + (ny - it.sy) * (ny - it.sy);
          if (d2 > r2_max || !within[static_cast<std::size_t>(d2)]) continue;
          buckets[static_cast<std::size_t>(d2)].push_back({nx, ny, it.sx, it.sy});
        }
      }
    }
    buckets[b] = {};
  }
  return out;
}

TEST(GridPathPlanner, InflationIsThePlainBucketOrderCellForCell) {
  std::mt19937 rng(11);
  // Sizes with lethal cells on every edge and in the last column (where the row scan ends).
  for (const auto& [w, h] :
       {std::pair{1, 1}, std::pair{7, 3}, std::pair{64, 37}, std::pair{120, 80}}) {
    for (const double lethal : {0.0, 0.01, 0.1, 0.5}) {
      CostGrid g;
      g.width = w;
      g.height = h;
      g.resolution_m = 0.05;
      g.cost.resize(static_cast<std::size_t>(w * h));
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (std::uint8_t& c : g.cost) {
        const double x = u(rng);
        c = x < lethal         ? kLethal
            : x < lethal + 0.2 ? kNoInformation
            : x < lethal + 0.3 ? 40
                               : kFreeSpace;
      }
      g.cost[g.index(w - 1, h - 1)] = kLethal;
      GridPathParams params;
      for (const double radius : {params.inflation_radius_m, 1.2}) {
        params.inflation_radius_m = radius;
        const CostGrid fast = inflate(g, params);
        const CostGrid plain = plain_inflate(g, params);
        ASSERT_EQ(fast.cost, plain.cost) << w << " x " << h << ", lethal " << lethal;
      }
    }
  }
}

}  // namespace
}  // namespace rb5::baselines
