#include "sim/depth_geometry.hpp"

#include <limits>

namespace rb5::sim {

namespace {

constexpr float kNoHit = std::numeric_limits<float>::max();

}  // namespace

void true_depth_row(const GeometryRow& row, float* z_m, std::size_t width) {
  const float zc = row.camera_z_m;
  for (std::size_t u = 0; u < width; ++u) {
    const DepthBinCast& bin = row.bins[row.pixel_bin[u]];
    const float s = row.pixel_slope[u];
    // Computed, not tabled: two more 4-byte tables would add 40 % to the 10 bytes per pixel
    // that stream from memory every frame.
    const float r_floor = s < 0.0f ? zc / -s : kNoHit;
    const DepthRun* runs = &row.runs[bin.first];
    float hit = kNoHit;
    for (std::size_t k = 0; k < bin.count; ++k) {
      const DepthRun& run = runs[k];
      if (r_floor <= run.r_in_m) break;
      if (zc + s * run.r_in_m <= run.height_m) {
        hit = run.r_in_m;
        break;
      }
      if (s < 0.0f) {
        const float r_top = (run.height_m - zc) / s;
        if (r_top < run.r_out_m) {
          hit = r_top;
          break;
        }
      }
    }
    if (hit == kNoHit && r_floor <= bin.cast_range_m) hit = r_floor;
    // Beyond the sensor's reach there is no stereo match: invalid, whatever the noise would
    // say (a 24 m wall with sigma = 0.0075 z^2 = 4.3 m would otherwise, now and then, come back
    // as a phantom return a few decimetres in front of the camera).
    const bool ok = hit < kNoHit && hit * row.pixel_depth_per_m[u] <= row.max_range_m;
    z_m[u] = ok ? hit * row.pixel_depth_per_m[u] : 0.0f;
  }
}

}  // namespace rb5::sim
