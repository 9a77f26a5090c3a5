#include "sim/reachable_space.hpp"

#include <cmath>
#include <deque>
#include <numbers>

#include "common/polygon.hpp"

namespace rb5::sim {

namespace {

// True when a blocking cell's centre (the cells beyond the grid's edge included) lies nearer than
// `within_m` to `p_map`.
bool blocking_centre_within(const CollisionMap& collision, const Vec2& p_map, double within_m) {
  const HeightGrid& g = collision.grid();
  const GridIndex lo = g.cell_of(p_map - Vec2(within_m, within_m));
  const GridIndex hi = g.cell_of(p_map + Vec2(within_m, within_m));
  const double within2 = within_m * within_m;
  for (int iy = lo.iy; iy <= hi.iy; ++iy) {
    for (int ix = lo.ix; ix <= hi.ix; ++ix) {
      if (collision.blocked(ix, iy) && (g.centre_of(ix, iy) - p_map).squaredNorm() < within2) {
        return true;
      }
    }
  }
  return false;
}

template <typename Visit>
void flood(const HeightGrid& g, const std::vector<std::uint8_t>& fits, int sx, int sy,
           std::vector<std::uint8_t>& seen, const std::vector<std::uint8_t>* allowed,
           Visit&& visit) {
  std::deque<GridIndex> queue;
  queue.push_back({sx, sy});
  seen[g.index(sx, sy)] = 1;
  while (!queue.empty()) {
    const GridIndex c = queue.front();
    queue.pop_front();
    visit(c);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = c.ix + dx, ny = c.iy + dy;
        if ((dx == 0 && dy == 0) || !g.contains(nx, ny)) continue;
        const std::size_t i = g.index(nx, ny);
        if (!fits[i]) continue;
        if (allowed != nullptr && !(*allowed)[i]) continue;
        if (seen[i]) continue;
        seen[i] = 1;
        queue.push_back({nx, ny});
      }
    }
  }
}

// Directions searched from a cell for a centre that sees it: 32 (11.25 deg apart: 0.6 m between
// neighbouring rays at 3 m, finer than a passage the robot fits in).
constexpr int kViewDirections = 32;

// True when a reachable centre lies within [near_m, far_m] of cell (ix, iy) along one of the
// directions with no blocking cell between. Most cells succeed along the first direction tried
// after a few steps; only cells in dead ends walk all of them.
bool visible_from_a_centre(const CollisionMap& collision, const std::vector<std::uint8_t>& centre,
                           int ix, int iy, const ViewLimits& view) {
  const HeightGrid& g = collision.grid();
  const double step = 0.5 * g.resolution_m;
  const Vec2 from = g.centre_of(ix, iy);
  for (int k = 0; k < kViewDirections; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kViewDirections;
    const Vec2 d(std::cos(a), std::sin(a));
    for (double r = step; r <= view.far_m; r += step) {
      const GridIndex c = g.cell_of(from + r * d);
      if (collision.blocked(c.ix, c.iy)) break;
      if (r >= view.near_m && centre[g.index(c.ix, c.iy)]) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<std::uint8_t> fitting_centres(const CollisionMap& collision) {
  const HeightGrid& g = collision.grid();
  const double fit = collision.fit_clearance_m();
  const double half = 0.5 * g.resolution_m;
  // Nowhere in a cell is farther than half its diagonal from its centre.
  const double none_below = fit - std::sqrt(2.0) * half;
  std::vector<std::uint8_t> fits(g.size(), 0);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (collision.blocked(ix, iy)) continue;
      const double clearance = collision.clearance_m(ix, iy);
      std::uint8_t& f = fits[g.index(ix, iy)];
      if (clearance >= fit) {
        f = 1;
      } else if (clearance >= none_below) {
        // The centre is too near; a point at the cell's edge or corner may not be (a doorway
        // of an even number of cells fits the body between two cells, not at either centre).
        const Vec2 c = g.centre_of(ix, iy);
        for (int k = 0; k < 8 && f == 0; ++k) {
          const double a = k * std::numbers::pi / 4.0;
          const double r = (k % 2 == 0) ? half : std::sqrt(2.0) * half;
          const Vec2 p = c + Vec2(r * std::cos(a), r * std::sin(a));
          if (!blocking_centre_within(collision, p, fit)) f = 1;
        }
      }
    }
  }
  return fits;
}

ReachableSpace compute_reachable_space(const CollisionMap& collision, const Vec2& start_map,
                                       const std::vector<Vec2>& boundary_map,
                                       const ViewLimits& view) {
  const HeightGrid& g = collision.grid();
  ReachableSpace out;
  out.centre.assign(g.size(), 0);
  out.free.assign(g.size(), 0);
  out.fits = fitting_centres(collision);
  const GridIndex s = g.cell_of(start_map);
  if (!g.contains(s.ix, s.iy) || collision.blocked(s.ix, s.iy)) return out;
  // The start itself may be tighter than half the width (a start in a narrow spot): seed from it
  // and its fitting neighbours.
  out.centre[g.index(s.ix, s.iy)] = 1;
  std::vector<std::uint8_t> seen(g.size(), 0);
  std::vector<std::uint8_t> in_v(g.size(), 1);
  if (boundary_map.size() >= 3) {
    for (int iy = 0; iy < g.height; ++iy) {
      for (int ix = 0; ix < g.width; ++ix) {
        in_v[g.index(ix, iy)] = point_in_polygon(boundary_map, g.centre_of(ix, iy)) ? 1 : 0;
      }
    }
  }
  flood(g, out.fits, s.ix, s.iy, seen, &in_v,
        [&](const GridIndex& c) { out.centre[g.index(c.ix, c.iy)] = 1; });
  std::vector<float> to_centre = distance_to_mask_m(out.centre, g.width, g.height, g.resolution_m);
  const double reach = collision.robot().half_width_m() + 0.5 * g.resolution_m;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (out.centre[i]) ++out.centre_cells;
    const bool blocking = static_cast<double>(g.height_m[i]) >= collision.robot().clearance_m;
    if (!blocking && g.unknown[i] == 0 && static_cast<double>(to_centre[i]) <= reach && in_v[i]) {
      const int ix = static_cast<int>(i % static_cast<std::size_t>(g.width));
      const int iy = static_cast<int>(i / static_cast<std::size_t>(g.width));
      if (view.far_m > 0.0 && !visible_from_a_centre(collision, out.centre, ix, iy, view)) {
        ++out.blind_cells;
        continue;
      }
      out.free[i] = 1;
      ++out.free_cells;
    }
  }
  return out;
}

std::vector<int> label_centre_components(const CollisionMap& collision, int& component_count) {
  const HeightGrid& g = collision.grid();
  std::vector<int> label(g.size(), 0);
  component_count = 0;
  std::vector<std::uint8_t> seen(g.size(), 0);
  const std::vector<std::uint8_t> fits = fitting_centres(collision);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (label[g.index(ix, iy)] != 0 || !fits[g.index(ix, iy)]) continue;
      ++component_count;
      const int id = component_count;
      flood(g, fits, ix, iy, seen, nullptr,
            [&](const GridIndex& c) { label[g.index(c.ix, c.iy)] = id; });
    }
  }
  return label;
}

}  // namespace rb5::sim
