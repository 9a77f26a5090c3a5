#include "sim/coverage_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/polygon.hpp"

namespace rb5::sim {

CoverageTracker::CoverageTracker(const World& world, const ReachableSpace& reachable,
                                 double range_limit_m)
    : world_(world),
      reachable_(reachable),
      range_limit_m_(range_limit_m),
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

const std::vector<std::size_t>& CoverageTracker::observe(const DepthCamera& camera) {
  newly_detected_.clear();
  const HeightGrid& g = world_.grid;
  const double res = g.resolution_m;
  const Vec2 o = camera.camera_ground_map();
  const double base_yaw = camera.camera_yaw_map_rad();
  const double step = 0.5 * res;
  for (std::size_t b = 0; b < camera.bin_count(); ++b) {
    const double a = base_yaw + camera.bin_bearing_base_rad(b);
    const Vec2 d(std::cos(a), std::sin(a));
    const double r_end = std::min(range_limit_m_, camera.bin_block_range_m(b) + step);
    for (double r = 0.0; r <= r_end; r += step) {
      const GridIndex c = g.cell_of(o + r * d);
      if (!g.contains(c.ix, c.iy)) break;
      const std::size_t i = g.index(c.ix, c.iy);
      const std::int16_t id = obstacle_id_[i];
      if (id >= 0 && !detected_[static_cast<std::size_t>(id)]) {
        detected_[static_cast<std::size_t>(id)] = 1;
        newly_detected_.push_back(static_cast<std::size_t>(id));
      }
      if (!seen_[i]) {
        seen_[i] = 1;
        if (reachable_.free[i]) ++seen_free_cells_;
      }
    }
  }
  return newly_detected_;
}

}  // namespace rb5::sim
