// The simulated D435's first pass for one image row (DepthCamera::render): each pixel's true depth
// from the runs its bearing bin's 2D ray met (sim/depth_camera.hpp). A pixel's ray has a fixed bin,
// vertical slope s and optical depth per metre of horizontal distance; it takes the first run
// whose face (zc + s * r_in <= height) or top ((height - zc) / s < r_out, looking down) it meets,
// unless the floor (zc / -s) comes first; else the floor within the bin's cast range.
//
// A pixel at a time, a data-dependent walk over the runs. (An AVX-512 build, sixteen pixels at a
// time with gathers, measured about 20 % slower per frame on this project's AMD EPYC and was
// dropped: rb5_bench_sim BM_DepthCameraFrame, 1.32 vs 1.08 ms CPU with noise.)
#pragma once

#include <cstddef>
#include <cstdint>

namespace rb5::sim {

/// A run of cells of one height along a bin's 2D ray [m from the camera's ground point].
struct DepthRun {
  float r_in_m;
  float r_out_m;
  float height_m;
};

/// One bearing bin's cast: its runs are runs[first, first + count).
struct DepthBinCast {
  std::uint32_t first;
  std::uint32_t count;
  float cast_range_m;  ///< how far the bin was cast
};

/// One row's pixels (width entries each) and the frame's casts.
struct GeometryRow {
  const std::uint16_t* pixel_bin = nullptr;
  const float* pixel_slope = nullptr;        ///< dz / d(horizontal distance) of the pixel ray
  const float* pixel_depth_per_m = nullptr;  ///< optical z per metre of horizontal distance
  const DepthBinCast* bins = nullptr;
  const DepthRun* runs = nullptr;
  float camera_z_m = 0.0f;   ///< the camera's height above the floor
  float max_range_m = 0.0f;  ///< depths beyond this come out 0 (no stereo match)
};

/// z_m[u] = the pixel's true optical depth [m], or 0 for no return, for u < width.
void true_depth_row(const GeometryRow& row, float* z_m, std::size_t width);

}  // namespace rb5::sim
