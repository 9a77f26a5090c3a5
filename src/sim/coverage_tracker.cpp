#include "sim/coverage_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/polygon.hpp"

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
      detected_(world.obstacles.size(), 0) {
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

namespace {

// floor(a / res), exactly as HeightGrid::cell_of computes it, but with a multiplication: the
// product differs from the quotient by a few ulps (under 1e-11 cells on a 5000-cell map), so only
// a product that close to a whole number is divided again. The coverage truth samples each of
// the camera's ~900 bearing bins every half cell: two divisions per sample were most of its cost.
inline int floor_div(double a, double res, double inv_res) {
  const double q = a * inv_res;
  const double f = std::floor(q);
  if (q - f > 1e-9 && f + 1.0 - q > 1e-9) return static_cast<int>(f);
  return static_cast<int>(std::floor(a / res));
}

}  // namespace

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
  const double res = g.resolution_m;
  const double inv_res = 1.0 / res;
  const Vec2 o = camera.camera_ground_map();
  const double base_yaw = camera.camera_yaw_map_rad();
  const double step = 0.5 * res;
  const bool named_obstacles = !world_.obstacles.empty();
  for (std::size_t b = 0; b < camera.bin_count(); ++b) {
    const double a = base_yaw + camera.bin_bearing_base_rad(b);
    const Vec2 d(std::cos(a), std::sin(a));
    const double r_end = std::min(range_limit_m_, camera.bin_block_range_m(b) + step);
    std::size_t last = g.size();  // the previous sample's cell: the next one is often the same
    bool last_far = false;
    for (double r = 0.0; r <= r_end; r += step) {
      const bool far = r >= near_m_;
      // Obstacles are seen at any range (their faces rise into the image); floor only beyond
      // the blind zone. Without named obstacles the blind zone holds nothing to do but the
      // walk along the ray (the same samples, so the same cells beyond it).
      if (!far && !named_obstacles) continue;
      const Vec2 p = o + r * d;
      const int ix = floor_div(p.x() - g.origin_map.x(), res, inv_res);
      const int iy = floor_div(p.y() - g.origin_map.y(), res, inv_res);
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
