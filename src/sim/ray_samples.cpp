#include "sim/ray_samples.hpp"

#include <cmath>

#include "sim/cpu_features.hpp"

namespace rb5::sim {

namespace {

// floor(a / res), exactly as HeightGrid::cell_of computes it, but with a multiplication: the
// product differs from the quotient by a few ulps (under 1e-11 cells on a 5000-cell map), so only
// a product that close to a whole number takes the quotient. Both are computed and one selected:
// a branch would stop the vectoriser.
[[gnu::always_inline]] inline std::int32_t floor_div(double a, double res, double inv_res) {
  const double q = a * inv_res;
  const double f = std::floor(q);
  const double f_exact = std::floor(a / res);
  const bool clear = (q - f > 1e-9) & (f + 1.0 - q > 1e-9);
  return static_cast<std::int32_t>(clear ? f : f_exact);
}

[[gnu::always_inline]] inline void cells_loop(const RaySamples& ray, const double* __restrict r_m,
                                              std::size_t n, std::int32_t* __restrict ix,
                                              std::int32_t* __restrict iy) {
  const double res = ray.resolution_m;
  const double inv_res = 1.0 / res;
  for (std::size_t k = 0; k < n; ++k) {
    const double px = ray.origin_x_m + r_m[k] * ray.dir_x;
    const double py = ray.origin_y_m + r_m[k] * ray.dir_y;
    ix[k] = floor_div(px - ray.grid_x_m, res, inv_res);
    iy[k] = floor_div(py - ray.grid_y_m, res, inv_res);
  }
}

}  // namespace

void ray_sample_cells_portable(const RaySamples& ray, const double* r_m, std::size_t n,
                               std::int32_t* ix, std::int32_t* iy) {
  cells_loop(ray, r_m, n, ix, iy);
}

#if defined(__x86_64__) && defined(__GNUC__)
// AVX2 only (no FMA contraction): vroundpd for floor, four lanes.
__attribute__((target("avx2"))) void ray_sample_cells_avx2(const RaySamples& ray, const double* r_m,
                                                           std::size_t n, std::int32_t* ix,
                                                           std::int32_t* iy) {
  cells_loop(ray, r_m, n, ix, iy);
}
#else
void ray_sample_cells_avx2(const RaySamples& ray, const double* r_m, std::size_t n,
                           std::int32_t* ix, std::int32_t* iy) {
  cells_loop(ray, r_m, n, ix, iy);
}
#endif

void ray_sample_cells(const RaySamples& ray, const double* r_m, std::size_t n, std::int32_t* ix,
                      std::int32_t* iy) {
  if (avx2_available()) {
    ray_sample_cells_avx2(ray, r_m, n, ix, iy);
  } else {
    ray_sample_cells_portable(ray, r_m, n, ix, iy);
  }
}

}  // namespace rb5::sim
