#include "sim/coverage_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/polygon.hpp"
#include "sim/ray_samples.hpp"

namespace rb5::sim {

double floor_blind_distance_m(const CameraConfig& camera) {
  const CameraIntrinsics& in = camera.intrinsics;
  // The lowest pixel row's angle below the horizontal.
  const double down_rad =
      camera.extrinsics.pitch_down_rad + std::atan((in.height_px - 1 - in.cy_px) / in.fy_px);
  if (!(down_rad > 0.0)) return std::numeric_limits<double>::infinity();
  return std::max(camera.extrinsics.z_m / std::tan(down_rad), 0.0);
}

ViewLimits camera_view_limits(const CameraConfig& camera, double range_limit_m) {
  return {camera.extrinsics.x_m + floor_blind_distance_m(camera),
          camera.extrinsics.x_m + range_limit_m};
}

CoverageTracker::CoverageTracker(const World& world, const ReachableSpace& reachable,
                                 double range_limit_m, double near_m)
    : world_(world),
      reachable_(reachable),
      range_limit_m_(range_limit_m),
      near_m_(near_m),
      seen_(world.grid.size(), 0),
      obstacle_id_(world.grid.size(), -1),
      detected_(world.obstacles.size(), 0),
      step_m_(0.5 * world.grid.resolution_m) {
  if (!(range_limit_m >= 0.0 && range_limit_m <= 1e4) || !(world.grid.resolution_m > 0.0)) {
    throw std::invalid_argument("CoverageTracker: range limit " + std::to_string(range_limit_m) +
                                " m must be in [0, 1e4] and the grid resolution > 0");
  }
  // The sample ranges along every ray, every half cell from 0, accumulated as the walk always
  // did (r += step), up to the range limit and one beyond it.
  for (double r = 0.0;; r += step_m_) {
    sample_r_m_.push_back(r);
    if (r > range_limit_m) break;
  }
  sample_ix_.assign(sample_r_m_.size(), 0);
  sample_iy_.assign(sample_r_m_.size(), 0);
  const HeightGrid& g = world.grid;
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    const auto& outline = world.obstacles[k].outline_map;
    if (outline.size() < 3) continue;
    Vec2 lo = outline[0], hi = outline[0];
    for (const Vec2& p : outline) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // One cell of margin: the obstacle's rasterised cells sit on its outline.
    const GridIndex a = g.cell_of(lo - Vec2::Constant(g.resolution_m));
    const GridIndex b = g.cell_of(hi + Vec2::Constant(g.resolution_m));
    for (int iy = std::max(0, a.iy); iy <= std::min(g.height - 1, b.iy); ++iy) {
      for (int ix = std::max(0, a.ix); ix <= std::min(g.width - 1, b.ix); ++ix) {
        const Vec2 c = g.centre_of(ix, iy);
        if (g.height_m[g.index(ix, iy)] > 0.0f && point_in_polygon(outline, c)) {
          obstacle_id_[g.index(ix, iy)] = static_cast<std::int16_t>(k);
        }
      }
    }
  }
}

void CoverageTracker::detect(std::size_t cell) {
  const std::int16_t id = obstacle_id_[cell];
  if (id >= 0 && !detected_[static_cast<std::size_t>(id)]) {
    detected_[static_cast<std::size_t>(id)] = 1;
    newly_detected_.push_back(static_cast<std::size_t>(id));
  }
}

const std::vector<std::size_t>& CoverageTracker::observe(const DepthCamera& camera) {
  newly_detected_.clear();
  const HeightGrid& g = world_.grid;
  const Vec2 o = camera.camera_ground_map();
  const double base_yaw = camera.camera_yaw_map_rad();
  const bool named_obstacles = !world_.obstacles.empty();
  RaySamples ray;
  ray.origin_x_m = o.x();
  ray.origin_y_m = o.y();
  ray.grid_x_m = g.origin_map.x();
  ray.grid_y_m = g.origin_map.y();
  ray.resolution_m = g.resolution_m;
  for (std::size_t b = 0; b < camera.bin_count(); ++b) {
    const double a = base_yaw + camera.bin_bearing_base_rad(b);
    ray.dir_x = std::cos(a);
    ray.dir_y = std::sin(a);
    const double r_end = std::min(range_limit_m_, camera.bin_block_range_m(b) + step_m_);
    // The samples r <= r_end (sample_r_m_ is increasing): first all their cells, then the walk.
    const auto n = static_cast<std::size_t>(
        std::upper_bound(sample_r_m_.begin(), sample_r_m_.end(), r_end) - sample_r_m_.begin());
    ray_sample_cells(ray, sample_r_m_.data(), n, sample_ix_.data(), sample_iy_.data());
    std::size_t last = g.size();  // the previous sample's cell: the next one is often the same
    bool last_far = false;
    for (std::size_t k = 0; k < n; ++k) {
      const bool far = sample_r_m_[k] >= near_m_;
      // Obstacles are seen at any range (their faces rise into the image); floor only beyond
      // the blind zone. Without named obstacles the blind zone holds nothing to do but the
      // walk along the ray (the same samples, so the same cells beyond it).
      if (!far && !named_obstacles) continue;
      const int ix = sample_ix_[k], iy = sample_iy_[k];
      if (!g.contains(ix, iy)) break;
      const std::size_t i = g.index(ix, iy);
      if (i == last && far == last_far) continue;  // nothing new: the same cell, the same zone
      last = i;
      last_far = far;
      if (named_obstacles) detect(i);
      if (far && !seen_[i]) {
        seen_[i] = 1;
        if (reachable_.free[i]) ++seen_free_cells_;
      }
    }
  }
  return newly_detected_;
}

}  // namespace rb5::sim
