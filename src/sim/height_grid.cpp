#include "sim/height_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace rb5::sim {

std::vector<std::uint8_t> blocking_mask(const HeightGrid& grid, double clearance_m) {
  std::vector<std::uint8_t> mask(grid.size(), 0);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    mask[i] = static_cast<double>(grid.height_m[i]) >= clearance_m ? 1 : 0;
  }
  return mask;
}

namespace {

// 1D squared distance transform of a sampled function f (lower envelope of parabolas) into d.
void edt_1d(const double* f, double* d, int* v, double* z, int n) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] = -inf stops this at k = 0
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int p = v[k];
    d[q] = (q - p) * (q - p) + f[p];
  }
}

// Columns transformed together: their cells are read and written a row at a time (a column on
// its own is one cell per row, a cache line fetched for every 8 bytes used).
constexpr int kColumnBlock = 16;

}  // namespace

std::vector<float> distance_to_mask_m(const std::vector<std::uint8_t>& mask, int width, int height,
                                      double resolution_m) {
  const double inf = 1e20;
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  const std::size_t n_max = std::max(w, h);
  std::vector<double> f(n_max * kColumnBlock), d(n_max * kColumnBlock), z(n_max + 1);
  std::vector<int> v(n_max);
  // Every cell is written by the column pass before it is read: no initial fill.
  const auto grid = std::make_unique_for_overwrite<double[]>(mask.size());
  for (std::size_t x0 = 0; x0 < w; x0 += kColumnBlock) {  // columns, a block at a time
    const std::size_t cols = std::min<std::size_t>(kColumnBlock, w - x0);
    for (std::size_t y = 0; y < h; ++y) {
      for (std::size_t j = 0; j < cols; ++j) f[j * h + y] = mask[y * w + x0 + j] ? 0.0 : inf;
    }
    for (std::size_t j = 0; j < cols; ++j) {
      edt_1d(&f[j * h], &d[j * h], v.data(), z.data(), height);
    }
    for (std::size_t y = 0; y < h; ++y) {
      for (std::size_t j = 0; j < cols; ++j) grid[y * w + x0 + j] = d[j * h + y];
    }
  }
  std::vector<float> out(mask.size());
  for (std::size_t y = 0; y < h; ++y) {  // rows, each straight into the result
    const double* row = &grid[y * w];
    edt_1d(row, d.data(), v.data(), z.data(), width);
    for (std::size_t x = 0; x < w; ++x) {
      out[y * w + x] =
          d[x] >= inf * 0.5 ? 1e9f : static_cast<float>(std::sqrt(d[x]) * resolution_m);
    }
  }
  return out;
}

}  // namespace rb5::sim
