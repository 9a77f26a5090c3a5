#include "baselines/frontier/grid_path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace rb5::baselines {

namespace {

constexpr std::uint8_t kInscribed = 253;
constexpr double kNeutral = 50.0;    // navfn COST_NEUTRAL
constexpr double kFactor = 0.8;      // navfn COST_FACTOR
constexpr double kObstacle = 253.0;  // navfn COST_OBS - 1: the dearest passable cell

// navfn's cell cost, or a negative number for an impassable cell.
double navfn_cost(std::uint8_t v, bool allow_unknown) {
  if (v < kInscribed) return std::min(kNeutral + kFactor * v, kObstacle);
  if (v == kNoInformation && allow_unknown) return kObstacle;
  return -1.0;
}

}  // namespace

void validate(const GridPathParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("frontier planner: " + what);
  };
  if (!(p.inscribed_radius_m > 0.0 && p.inscribed_radius_m < 5.0))
    bad("inscribed_radius_m must be in (0, 5) m");
  if (!(p.inflation_radius_m >= p.inscribed_radius_m && p.inflation_radius_m < 10.0))
    bad("inflation_radius_m must be in [inscribed_radius_m, 10) m");
  if (!(p.cost_scaling_factor > 0.0 && p.cost_scaling_factor < 1000.0))
    bad("cost_scaling_factor must be in (0, 1000) 1/m");
  if (!(p.escape_radius_m >= 0.0 && p.escape_radius_m < 5.0))
    bad("escape_radius_m must be in [0, 5) m");
}

CostGrid inflate(const CostGrid& grid, const GridPathParams& params) {
  CostGrid out = grid;
  if (grid.cost.empty()) return out;
  // costmap_2d's InflationLayer: cells are reached outwards from the lethal cells in order of
  // their distance to the lethal cell they came from (buckets of squared cell distance), each
  // cell once, with the cost of that distance from a table computed once.
  const int r = static_cast<int>(std::ceil(params.inflation_radius_m / grid.resolution_m));
  const int r2_max = r * r;
  std::vector<std::uint8_t> cost_at(static_cast<std::size_t>(r2_max) + 1, 0);
  std::vector<std::uint8_t> within(cost_at.size(), 0);
  for (int d2 = 0; d2 <= r2_max; ++d2) {
    const double d = grid.resolution_m * std::sqrt(static_cast<double>(d2));
    if (d > params.inflation_radius_m) continue;
    within[static_cast<std::size_t>(d2)] = 1;
    cost_at[static_cast<std::size_t>(d2)] =
        d <= params.inscribed_radius_m
            ? kInscribed
            : static_cast<std::uint8_t>(
                  252.0 * std::exp(-params.cost_scaling_factor * (d - params.inscribed_radius_m)));
  }
  struct Item {
    int ix, iy, sx, sy;  // the cell and the lethal cell it was reached from
  };
  // Speed (the same cells in the same order, so the same costs): bytes instead of bit vectors for
  // the flags, and the lethal cells found a row at a time with memchr (one inflation per plan, on
  // a grid of millions of cells).
  std::vector<std::vector<Item>> buckets(cost_at.size());
  std::vector<std::uint8_t> done(grid.cost.size(), 0);
  const auto w = static_cast<std::size_t>(grid.width);
  for (int iy = 0; iy < grid.height; ++iy) {
    const std::uint8_t* row = &grid.cost[grid.index(0, iy)];
    const std::uint8_t* end = row + w;
    for (const std::uint8_t* p = row;
         (p = static_cast<const std::uint8_t*>(
              std::memchr(p, kLethal, static_cast<std::size_t>(end - p)))) != nullptr;
         ++p) {
      const int ix = static_cast<int>(p - row);
      buckets[0].push_back({ix, iy, ix, iy});
    }
  }
  for (std::size_t b = 0; b < cost_at.size(); ++b) {
    // Pushes go to buckets >= b (a neighbour is never nearer the source), so index, not
    // iterators: the vector may grow while it is read.
    std::vector<Item>& bucket = buckets[b];
    const std::uint8_t c = cost_at[b];
    for (std::size_t k = 0; k < bucket.size(); ++k) {
      const Item it = bucket[k];
      const std::size_t i = grid.index(it.ix, it.iy);
      if (done[i]) continue;
      done[i] = 1;
      std::uint8_t& m = out.cost[i];
      if (m != kLethal) {
        // costmap_2d: an unknown cell takes the inflated cost only at inscribed level.
        if (m == kNoInformation) {
          if (c >= kInscribed) m = c;
        } else {
          m = std::max(m, c);
        }
      }
      for (int dy = -1; dy <= 1; ++dy) {
        const int ny = it.iy + dy;
        if (ny < 0 || ny >= grid.height) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = it.ix + dx;
          if ((dx == 0 && dy == 0) || nx < 0 || nx >= grid.width || done[grid.index(nx, ny)]) {
            continue;
          }
          const int d2 = (nx - it.sx) * (nx - it.sx) + (ny - it.sy) * (ny - it.sy);
          if (d2 > r2_max || !within[static_cast<std::size_t>(d2)]) continue;
          buckets[static_cast<std::size_t>(d2)].push_back({nx, ny, it.sx, it.sy});
        }
      }
    }
    bucket = {};
  }
  return out;
}

GridPath plan_grid_path(const CostGrid& g, const Vec2& start_map, const Vec2& goal_map,
                        const GridPathParams& params) {
  GridPath path;
  int sx = 0, sy = 0, gx = 0, gy = 0;
  if (!g.cell_of(start_map, sx, sy) || !g.cell_of(goal_map, gx, gy)) return path;
  const auto passable_cost = [&](int ix, int iy) {
    const std::uint8_t v = g.cost[g.index(ix, iy)];
    double c = navfn_cost(v, params.allow_unknown);
    if (c < 0.0 && v == kInscribed &&
        g.resolution_m * std::hypot(ix - sx, iy - sy) <= params.escape_radius_m) {
      c = kObstacle;
    }
    return c;
  };
  if (passable_cost(gx, gy) < 0.0) return path;  // navfn: the goal is in an obstacle
  const std::size_t n = g.cost.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<bool> closed(n, false);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int start = static_cast<int>(g.index(sx, sy)), goal = static_cast<int>(g.index(gx, gy));
  const auto heuristic = [&](int ix, int iy) { return kNeutral * std::hypot(ix - gx, iy - gy); };
  dist[static_cast<std::size_t>(start)] = 0.0;
  open.push({heuristic(sx, sy), start});
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (closed[static_cast<std::size_t>(cur)]) continue;
    closed[static_cast<std::size_t>(cur)] = true;
    if (cur == goal) break;
    const int cx = cur % g.width, cy = cur / g.width;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !g.contains(cx + dx, cy + dy)) continue;
        const double c = passable_cost(cx + dx, cy + dy);
        if (c < 0.0) continue;
        const int j = static_cast<int>(g.index(cx + dx, cy + dy));
        const double d =
            dist[static_cast<std::size_t>(cur)] + c * ((dx != 0 && dy != 0) ? M_SQRT2 : 1.0);
        if (d < dist[static_cast<std::size_t>(j)]) {
          dist[static_cast<std::size_t>(j)] = d;
          parent[static_cast<std::size_t>(j)] = cur;
          open.push({d + heuristic(cx + dx, cy + dy), j});
        }
      }
    }
  }
  if (!closed[static_cast<std::size_t>(goal)]) return path;
  path.found = true;
  path.cost = dist[static_cast<std::size_t>(goal)];
  for (int cur = goal; cur != -1; cur = parent[static_cast<std::size_t>(cur)]) {
    path.waypoints_map.push_back(g.centre_of(cur % g.width, cur / g.width));
  }
  std::reverse(path.waypoints_map.begin(), path.waypoints_map.end());
  return path;
}

}  // namespace rb5::baselines
