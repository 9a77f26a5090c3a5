#include "baselines/frontier/frontier_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace rb5::baselines {

namespace {

// costmap_tools.h's neighbourhoods, in its order (left, right, down, up, then the diagonals).
int nhood4(const CostGrid& g, std::size_t idx, std::size_t out[4]) {
  const std::size_t w = static_cast<std::size_t>(g.width), h = static_cast<std::size_t>(g.height);
  int n = 0;
  if (idx % w > 0) out[n++] = idx - 1;
  if (idx % w < w - 1) out[n++] = idx + 1;
  if (idx >= w) out[n++] = idx - w;
  if (idx < w * (h - 1)) out[n++] = idx + w;
  return n;
}

int nhood8(const CostGrid& g, std::size_t idx, std::size_t out[8]) {
  const std::size_t w = static_cast<std::size_t>(g.width), h = static_cast<std::size_t>(g.height);
  int n = nhood4(g, idx, out);
  const bool left = idx % w > 0, right = idx % w < w - 1, low = idx >= w, high = idx < w * (h - 1);
  if (left && low) out[n++] = idx - 1 - w;
  if (left && high) out[n++] = idx - 1 + w;
  if (right && low) out[n++] = idx + 1 - w;
  if (right && high) out[n++] = idx + 1 + w;
  return n;
}

// costmap_tools.h's nearestCell: BFS over 8-neighbours for the first cell of the value.
bool nearest_cell(const CostGrid& g, std::size_t start, std::uint8_t value, std::size_t& result) {
  std::vector<bool> visited(g.cost.size(), false);
  std::queue<std::size_t> bfs;
  bfs.push(start);
  visited[start] = true;
  std::size_t nbr[8];
  while (!bfs.empty()) {
    const std::size_t idx = bfs.front();
    bfs.pop();
    if (g.cost[idx] == value) {
      result = idx;
      return true;
    }
    const int n = nhood8(g, idx, nbr);
    for (int k = 0; k < n; ++k) {
      if (!visited[nbr[k]]) {
        visited[nbr[k]] = true;
        bfs.push(nbr[k]);
      }
    }
  }
  return false;
}

struct Search {
  const CostGrid& g;
  const Vec2 origin;  // SLAM map origin in the map frame
  std::vector<bool> frontier_flag;

  Vec2 slam_world(std::size_t idx) const {
    const int ix = static_cast<int>(idx % static_cast<std::size_t>(g.width));
    const int iy = static_cast<int>(idx / static_cast<std::size_t>(g.width));
    return g.centre_of(ix, iy) - origin;
  }

  bool is_new_frontier_cell(std::size_t idx) const {
    if (g.cost[idx] != kNoInformation || frontier_flag[idx]) return false;
    std::size_t nbr[4];
    const int n = nhood4(g, idx, nbr);
    for (int k = 0; k < n; ++k) {
      if (g.cost[nbr[k]] == kFreeSpace) return true;
    }
    return false;
  }

  Frontier build(std::size_t initial, std::size_t reference) {
    Frontier out;
    out.size = 1;
    out.min_distance = std::numeric_limits<double>::infinity();
    out.initial_map = slam_world(initial) + origin;
    Vec2 centroid = Vec2::Zero();  // in explore_lite's (SLAM map) frame
    const Vec2 ref = slam_world(reference);
    std::queue<std::size_t> bfs;
    bfs.push(initial);
    std::size_t nbr[8];
    while (!bfs.empty()) {
      const std::size_t idx = bfs.front();
      bfs.pop();
      const int n = nhood8(g, idx, nbr);
      for (int k = 0; k < n; ++k) {
        if (!is_new_frontier_cell(nbr[k])) continue;
        frontier_flag[nbr[k]] = true;
        const Vec2 w = slam_world(nbr[k]);
        out.points_map.push_back(w + origin);
        ++out.size;
        centroid += w;
        const double d = (ref - w).norm();
        if (d < out.min_distance) {
          out.min_distance = d;
          out.middle_map = w + origin;
        }
        bfs.push(nbr[k]);
      }
    }
    out.centroid_map = centroid / static_cast<double>(out.size) + origin;
    return out;
  }
};

}  // namespace

std::vector<Frontier> search_frontiers(const CostGrid& g, const Vec2& robot_map,
                                       const Vec2& slam_origin_map,
                                       const FrontierSearchParams& params) {
  std::vector<Frontier> list;
  int mx = 0, my = 0;
  if (!g.cell_of(robot_map, mx, my)) return list;
  Search s{g, slam_origin_map, std::vector<bool>(g.cost.size(), false)};
  std::vector<bool> visited(g.cost.size(), false);
  std::queue<std::size_t> bfs;
  const std::size_t pos = g.index(mx, my);
  std::size_t clear = pos;
  bfs.push(nearest_cell(g, pos, kFreeSpace, clear) ? clear : pos);
  visited[bfs.front()] = true;
  std::size_t nbr[4];
  while (!bfs.empty()) {
    const std::size_t idx = bfs.front();
    bfs.pop();
    const int n = nhood4(g, idx, nbr);
    for (int k = 0; k < n; ++k) {
      const std::size_t j = nbr[k];
      if (g.cost[j] <= g.cost[idx] && !visited[j]) {
        visited[j] = true;
        bfs.push(j);
      } else if (s.is_new_frontier_cell(j)) {
        s.frontier_flag[j] = true;
        Frontier f = s.build(j, pos);
        if (static_cast<double>(f.size) * g.resolution_m >= params.min_frontier_size_m) {
          list.push_back(std::move(f));
        }
      }
    }
  }
  for (Frontier& f : list) {
    f.cost = params.potential_scale * f.min_distance * g.resolution_m -
             params.gain_scale * static_cast<double>(f.size) * g.resolution_m;
  }
  std::stable_sort(list.begin(), list.end(),
                   [](const Frontier& a, const Frontier& b) { return a.cost < b.cost; });
  return list;
}

}  // namespace rb5::baselines
