#include "sim/height_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rb5::sim {

std::vector<std::uint8_t> blocking_mask(const HeightGrid& grid, double clearance_m) {
  std::vector<std::uint8_t> mask(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    mask[i] = static_cast<double>(grid.height_m[i]) >= clearance_m ? 1 : 0;
  }
  return mask;
}

namespace {

// 1D squared distance transform of a sampled function f (lower envelope of parabolas).
void edt_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
            std::vector<double>& z, int n) {
  const auto at = [](auto& a, int i) -> auto& {
    return a[static_cast<std::size_t>(i)];
  };
  int k = 0;
  at(v, 0) = 0;
  at(z, 0) = -std::numeric_limits<double>::infinity();
  at(z, 1) = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    while (true) {
      const int p = at(v, k);
      s = ((at(f, q) + q * q) - (at(f, p) + p * p)) / (2.0 * (q - p));
      if (s > at(z, k)) break;
      --k;  // z[0] = -inf stops this at k = 0
    }
    ++k;
    at(v, k) = q;
    at(z, k) = s;
    at(z, k + 1) = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(k) + 1] < q) ++k;
    const int p = v[static_cast<std::size_t>(k)];
    d[static_cast<std::size_t>(q)] = (q - p) * (q - p) + f[static_cast<std::size_t>(p)];
  }
}

}  // namespace

std::vector<float> distance_to_mask_m(const std::vector<std::uint8_t>& mask, int width, int height,
                                      double resolution_m) {
  const double inf = 1e20;
  const int n_max = std::max(width, height);
  std::vector<double> f(static_cast<std::size_t>(n_max)), d(static_cast<std::size_t>(n_max)),
      z(static_cast<std::size_t>(n_max) + 1);
  std::vector<int> v(static_cast<std::size_t>(n_max));
  std::vector<double> grid(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) grid[i] = mask[i] ? 0.0 : inf;
  const auto at = [width](int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(x);
  };
  for (int x = 0; x < width; ++x) {  // columns
    for (int y = 0; y < height; ++y) f[static_cast<std::size_t>(y)] = grid[at(x, y)];
    edt_1d(f, d, v, z, height);
    for (int y = 0; y < height; ++y) grid[at(x, y)] = d[static_cast<std::size_t>(y)];
  }
  for (int y = 0; y < height; ++y) {  // rows
    for (int x = 0; x < width; ++x) f[static_cast<std::size_t>(x)] = grid[at(x, y)];
    edt_1d(f, d, v, z, width);
    for (int x = 0; x < width; ++x) grid[at(x, y)] = d[static_cast<std::size_t>(x)];
  }
  std::vector<float> out(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    out[i] = grid[i] >= inf * 0.5 ? 1e9f : static_cast<float>(std::sqrt(grid[i]) * resolution_m);
  }
  return out;
}

}  // namespace rb5::sim
