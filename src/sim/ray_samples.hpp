// The grid cells of the coverage truth's samples along one ray (CoverageTracker::observe): the
// sample at range r_m[k] is the point o + r_m[k] * d, and its cell is floor((p - grid origin) /
// resolution) per axis, computed as CoverageTracker always did (a product by 1 / resolution, and
// the quotient itself when the product lies within 1e-9 of a whole number).
//
// The per-sample arithmetic is one branch-free loop, built twice: portable, and on x86-64 for
// AVX2 (four samples at a time), chosen at run time. Same IEEE operations lane by lane, so the
// same cells; a test checks that.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rb5::sim {

struct RaySamples {
  double origin_x_m = 0.0, origin_y_m = 0.0;  ///< o: the ray's start, map frame
  double dir_x = 1.0, dir_y = 0.0;            ///< d: unit direction
  double grid_x_m = 0.0, grid_y_m = 0.0;      ///< the grid's origin (corner of cell 0, 0)
  double resolution_m = 1.0;
};

/// ix[k], iy[k] for k < n, from the sample ranges r_m[0, n).
void ray_sample_cells(const RaySamples& ray, const double* r_m, std::size_t n, std::int32_t* ix,
                      std::int32_t* iy);
/// The two builds (ray_sample_cells_avx2 only where avx2_available()).
void ray_sample_cells_portable(const RaySamples& ray, const double* r_m, std::size_t n,
                               std::int32_t* ix, std::int32_t* iy);
void ray_sample_cells_avx2(const RaySamples& ray, const double* r_m, std::size_t n,
                           std::int32_t* ix, std::int32_t* iy);

}  // namespace rb5::sim
