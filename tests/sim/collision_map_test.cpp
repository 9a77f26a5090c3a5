// The set-up's distance transform and the collision map's shared clearance field: exactly what the
// plain formulas give (the speed-ups must not move a single cell's value).
#include "sim/collision_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "common/robot_config.hpp"
#include "sim/height_grid.hpp"

namespace rb5::sim {
namespace {

// The distance [m] from each cell's centre to the nearest mask cell's centre by brute force, as
// distance_to_mask_m defines it (1e9 when there is none): sqrt of the integer squared cell
// distance, times the resolution, in double, then float.
std::vector<float> brute_force_distance_m(const std::vector<std::uint8_t>& mask, int width,
                                          int height, double resolution_m) {
  std::vector<float> out(mask.size(), 1e9f);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      long best = std::numeric_limits<long>::max();
      for (int my = 0; my < height; ++my) {
        for (int mx = 0; mx < width; ++mx) {
          if (!mask[static_cast<std::size_t>(my * width + mx)]) continue;
          const long d2 =
              static_cast<long>(mx - x) * (mx - x) + static_cast<long>(my - y) * (my - y);
          best = std::min(best, d2);
        }
      }
      if (best != std::numeric_limits<long>::max()) {
        out[static_cast<std::size_t>(y * width + x)] =
            static_cast<float>(std::sqrt(static_cast<double>(best)) * resolution_m);
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> random_mask(int width, int height, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution on(density);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) *
                                 static_cast<std::size_t>(height));
  for (auto& m : mask) m = on(rng) ? 1 : 0;
  return mask;
}

TEST(HeightGrid, DistanceTransformIsTheBruteForceNearestCentreBitForBit) {
  // Widths below, at and above the transform's block of columns, and a remainder block.
  struct Case {
    int width, height;
    double density;
  };
  for (const Case c : {Case{37, 53, 0.02}, Case{16, 16, 0.1}, Case{17, 5, 0.3}, Case{1, 20, 0.1},
                       Case{20, 1, 0.1}, Case{33, 29, 0.0}, Case{9, 9, 1.0}}) {
    const std::vector<std::uint8_t> mask = random_mask(c.width, c.height, c.density, 7);
    const std::vector<float> fast = distance_to_mask_m(mask, c.width, c.height, 0.05);
    const std::vector<float> plain = brute_force_distance_m(mask, c.width, c.height, 0.05);
    ASSERT_EQ(fast.size(), plain.size());
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_EQ(fast[i], plain[i]) << c.width << " x " << c.height << ", cell " << i;
    }
  }
}

HeightGrid random_grid(int width, int height, unsigned seed) {
  HeightGrid g;
  g.resize(width, height);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> h(0.0f, 1.0f);
  for (float& v : g.height_m) v = h(rng) < 0.05f ? 2.5f : 0.0f;
  return g;
}

// The clearance field with the grid's edge as a wall, by brute force (CollisionMap's rule).
std::vector<float> plain_clearance_m(const HeightGrid& g, double clearance_m) {
  std::vector<float> c =
      brute_force_distance_m(blocking_mask(g, clearance_m), g.width, g.height, g.resolution_m);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const int to_edge = std::min({ix + 1, g.width - ix, iy + 1, g.height - iy});
      float& v = c[g.index(ix, iy)];
      v = std::min(v, static_cast<float>(to_edge * g.resolution_m));
    }
  }
  return c;
}

TEST(CollisionMap, TheClearanceFieldIsSharedOnlyForTheSameBlockingCells) {
  const RobotConfig robot;
  HeightGrid a = random_grid(41, 23, 3);
  const CollisionMap first(a, robot);
  EXPECT_EQ(first.clearance_grid_m(), plain_clearance_m(a, robot.clearance_m));
  // The same blocking cells (a low step changes no cell's blocking): the same field, not a copy.
  std::size_t free_cell = 0;
  while (a.height_m[free_cell] > 0.0f) ++free_cell;
  HeightGrid same = a;
  same.height_m[free_cell] = 0.05f;
  const CollisionMap second(same, robot);
  EXPECT_EQ(&second.clearance_grid_m(), &first.clearance_grid_m());
  // One more blocking cell: a field of its own, the plain one.
  HeightGrid changed = a;
  changed.height_m[free_cell] = 2.5f;
  const CollisionMap third(changed, robot);
  EXPECT_NE(&third.clearance_grid_m(), &first.clearance_grid_m());
  EXPECT_EQ(third.clearance_grid_m(), plain_clearance_m(changed, robot.clearance_m));
  // The same mask bytes in another shape (all free, 20 x 30 and 30 x 20): the edges differ.
  HeightGrid tall, wide;
  tall.resize(20, 30);
  wide.resize(30, 20);
  const CollisionMap tall_map(tall, robot);
  const CollisionMap wide_map(wide, robot);
  EXPECT_EQ(tall_map.clearance_grid_m(), plain_clearance_m(tall, robot.clearance_m));
  EXPECT_EQ(wide_map.clearance_grid_m(), plain_clearance_m(wide, robot.clearance_m));
  // Another cell size with the same cells: the field is in metres, so it differs too.
  HeightGrid fine = a;
  fine.resolution_m = 0.025;
  const CollisionMap fine_map(fine, robot);
  EXPECT_EQ(fine_map.clearance_grid_m(), plain_clearance_m(fine, robot.clearance_m));
  // The first map's field is untouched by the later ones.
  EXPECT_EQ(first.clearance_grid_m(), plain_clearance_m(a, robot.clearance_m));
}

}  // namespace
}  // namespace rb5::sim
