// The coverage truth's sample cells: the vectorised loop gives the cells of the scalar rule
// (floor of the product by 1 / resolution, the quotient near whole numbers), and the AVX2 build
// the same cells as the portable one.
#include "sim/ray_samples.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "sim/cpu_features.hpp"

namespace rb5::sim {
namespace {

int reference_floor_div(double a, double res) {
  const double q = a * (1.0 / res);
  const double f = std::floor(q);
  if (q - f > 1e-9 && f + 1.0 - q > 1e-9) return static_cast<int>(f);
  return static_cast<int>(std::floor(a / res));
}

struct Case {
  RaySamples ray;
  std::vector<double> r_m;
};

// Random rays over a 0.05 m grid, with ranges every half cell (as the tracker walks) and, for
// some rays, origins on cell edges and axis-aligned directions, where products land on whole
// numbers.
std::vector<Case> cases() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-20.0, 120.0), yaw(-3.2, 3.2);
  std::vector<Case> out;
  for (int k = 0; k < 200; ++k) {
    Case c;
    c.ray.resolution_m = k % 3 == 0 ? 0.05 : 0.1;
    c.ray.grid_x_m = k % 2 == 0 ? 0.0 : -12.3;
    c.ray.grid_y_m = k % 2 == 0 ? 0.0 : 4.05;
    const bool aligned = k % 4 == 0;
    c.ray.origin_x_m = aligned ? 0.05 * static_cast<int>(pos(rng)) : pos(rng);
    c.ray.origin_y_m = aligned ? 0.05 * static_cast<int>(pos(rng)) : pos(rng);
    const double a = aligned ? (k % 8 == 0 ? 0.0 : 1.5707963267948966) : yaw(rng);
    c.ray.dir_x = std::cos(a);
    c.ray.dir_y = std::sin(a);
    for (double r = 0.0; r <= 3.0 + 1e-12; r += 0.5 * c.ray.resolution_m) c.r_m.push_back(r);
    c.r_m.resize(c.r_m.size() - static_cast<std::size_t>(k % 5));  // odd lengths: vector tails
    out.push_back(c);
  }
  return out;
}

TEST(RaySamples, TheLoopGivesTheCellsOfTheScalarRule) {
  for (const Case& c : cases()) {
    const std::size_t n = c.r_m.size();
    std::vector<std::int32_t> ix(n), iy(n);
    ray_sample_cells_portable(c.ray, c.r_m.data(), n, ix.data(), iy.data());
    for (std::size_t k = 0; k < n; ++k) {
      const double px = c.ray.origin_x_m + c.r_m[k] * c.ray.dir_x;
      const double py = c.ray.origin_y_m + c.r_m[k] * c.ray.dir_y;
      ASSERT_EQ(ix[k], reference_floor_div(px - c.ray.grid_x_m, c.ray.resolution_m)) << k;
      ASSERT_EQ(iy[k], reference_floor_div(py - c.ray.grid_y_m, c.ray.resolution_m)) << k;
    }
  }
}

TEST(RaySamples, TheAvx2BuildGivesTheSameCellsAsThePortableOne) {
  if (!avx2_available()) GTEST_SKIP() << "this CPU has no AVX2";
  for (const Case& c : cases()) {
    const std::size_t n = c.r_m.size();
    std::vector<std::int32_t> ix(n), iy(n), ix2(n), iy2(n);
    ray_sample_cells_portable(c.ray, c.r_m.data(), n, ix.data(), iy.data());
    ray_sample_cells_avx2(c.ray, c.r_m.data(), n, ix2.data(), iy2.data());
    ASSERT_EQ(ix, ix2);
    ASSERT_EQ(iy, iy2);
  }
}

}  // namespace
}  // namespace rb5::sim
