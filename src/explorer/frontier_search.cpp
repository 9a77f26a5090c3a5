// The frontier search (see frontier_search.hpp).
#include "explorer/frontier_search.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "config/config.hpp"

namespace rb5 {

namespace {

// What the search needs of the configuration.
struct Params {
  explicit Params(const Config& c)
      : e(c.explorer),
        half_width_m(c.robot.half_width_m()),
        half_length_m(0.5 * c.robot.length_m),
        planning_clearance_m(c.robot.half_width_m() + c.planning.safety_margin_m),
        stop_distance_m(c.control.stop_distance_m),
        view_min_m(frontier_view_min_m(c)) {}
  const ExplorerConfig& e;
  double half_width_m;
  double half_length_m;
  double planning_clearance_m;
  double stop_distance_m;
  double view_min_m;
};

// One search over the bounding box [lo, hi] of the touched cells (plus a cell), in local indices.
class Search {
 public:
  Search(const ExploredGrid& grid, const Params& p, const std::vector<Vec2>& blacklist,
         const std::vector<Vec2>& asked, FrontierSearchBuffers& b, GridIndex lo, GridIndex hi)
      : grid_(grid),
        p_(p),
        blacklist_(blacklist),
        asked_(asked),
        b_(b),
        lo_(lo),
        hi_(hi),
        w_(hi.ix - lo.ix + 1),
        n_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(hi.iy - lo.iy + 1)),
        pocket_cells_(unknown_pocket_cells(p.e.frontier_min_unknown_m2, grid.cell_m())) {}

  FrontierTarget run(const Pose2& pose_map);

 private:
  std::size_t local(int ix, int iy) const {
    return static_cast<std::size_t>(iy - lo_.iy) * static_cast<std::size_t>(w_) +
           static_cast<std::size_t>(ix - lo_.ix);
  }
  GridIndex global(int l) const { return GridIndex{lo_.ix + l % w_, lo_.iy + l / w_}; }
  bool in_box(int ix, int iy) const {
    return ix >= lo_.ix && iy >= lo_.iy && ix <= hi_.ix && iy <= hi_.iy;
  }
  void compute_clearance();
  bool real_frontier(int ix, int iy) const;
  bool cluster_at_least(int ix, int iy, int cap);
  int dijkstra(double min_clearance_m, bool help_pass, int min_cluster_cells);
  int nearest_in_line(int help_cells);
  int approach_cell(const Vec2& frontier) const;
  void extract_path(int target, std::vector<Vec2>& path) const;

  const ExploredGrid& grid_;
  const Params& p_;
  bool near_any(const std::vector<Vec2>& places, const Vec2& p_map) const;

  const std::vector<Vec2>& blacklist_;
  const std::vector<Vec2>& asked_;  // frontiers not to ask a person for (asked or tried already)
  FrontierSearchBuffers& b_;
  GridIndex lo_, hi_;
  int w_;
  std::size_t n_;
  int pocket_cells_;  // frontier_min_unknown_m2 in cells
  int start_local_ = 0;
  Vec2 start_map_ = Vec2::Zero();
  std::size_t reachable_frontier_cells_ = 0;
};

// Distance to the nearest occupied cell, known up to path_wall_distance_m (brute-force
// inflation; farther is +inf). Each offset's distance is computed once per search, not once per
// occupied cell (the same float: a hypot per offset and occupied cell made the slowest steps on
// large maps), and each cell's stamp is clipped to the box instead of tested per offset.
void Search::compute_clearance() {
  const double cell = grid_.cell_m();
  b_.clearance.assign(n_, std::numeric_limits<float>::infinity());
  const int r_cells = static_cast<int>(std::ceil(p_.e.path_wall_distance_m / cell)) + 1;
  const int side = 2 * r_cells + 1;
  b_.clearance_stamp.resize(static_cast<std::size_t>(side) * static_cast<std::size_t>(side));
  for (int dy = -r_cells; dy <= r_cells; ++dy) {
    for (int dx = -r_cells; dx <= r_cells; ++dx) {
      b_.clearance_stamp[static_cast<std::size_t>((dy + r_cells) * side + dx + r_cells)] =
          static_cast<float>(cell * std::hypot(dx, dy));
    }
  }
  for (int iy = lo_.iy; iy <= hi_.iy; ++iy) {
    for (int ix = lo_.ix; ix <= hi_.ix; ++ix) {
      if (grid_.at(GridIndex{ix, iy}) != CellState::kOccupied) continue;
      const int x0 = std::max(lo_.ix, ix - r_cells), x1 = std::min(hi_.ix, ix + r_cells);
      const int y0 = std::max(lo_.iy, iy - r_cells), y1 = std::min(hi_.iy, iy + r_cells);
      for (int jy = y0; jy <= y1; ++jy) {
        float* c = &b_.clearance[local(x0, jy)];
        const float* d = &b_.clearance_stamp[static_cast<std::size_t>((jy - iy + r_cells) * side +
                                                                      x0 - ix + r_cells)];
        for (int k = 0; k <= x1 - x0; ++k) c[k] = std::min(c[k], d[k]);
      }
    }
  }
}

// A real frontier: a frontier cell the robot's body fits at (the margin aside), in a cluster,
// with more unseen behind it than a small enclosed pocket.
bool Search::real_frontier(int ix, int iy) const {
  if (!grid_.is_frontier(GridIndex{ix, iy}) || static_cast<double>(b_.clearance[local(ix, iy)]) <=
                                                   p_.half_width_m + p_.e.body_clearance_margin_m) {
    return false;
  }
  int neighbours = 0;
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int jx = ix + dx, jy = iy + dy;
      if (!in_box(jx, jy)) continue;
      neighbours += grid_.is_frontier(GridIndex{jx, jy}) ? 1 : 0;
    }
  }
  return neighbours >= p_.e.frontier_min_cells &&
         unknown_open_behind(grid_, GridIndex{ix, iy}, pocket_cells_, b_.pocket);
}

// Frontier cells 8-connected to (ix, iy), counted up to `cap` (cluster size test).
bool Search::cluster_at_least(int ix, int iy, int cap) {
  b_.cluster.clear();
  b_.cluster.push_back(static_cast<int>(local(ix, iy)));
  for (std::size_t q = 0;
       q < b_.cluster.size() && b_.cluster.size() < static_cast<std::size_t>(cap); ++q) {
    const GridIndex c = global(b_.cluster[q]);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = c.ix + dx, jy = c.iy + dy;
        if (!in_box(jx, jy) || !grid_.is_frontier(GridIndex{jx, jy})) continue;
        const int jl = static_cast<int>(local(jx, jy));
        if (std::find(b_.cluster.begin(), b_.cluster.end(), jl) == b_.cluster.end()) {
          b_.cluster.push_back(jl);
        }
      }
    }
  }
  return b_.cluster.size() >= static_cast<std::size_t>(cap);
}

// Dijkstra from the robot over free cells with `min_clearance_m` (cells near the start may have
// less: the robot has to be able to leave where it stands): step length times a penalty growing
// as the clearance falls under path_wall_distance_m. Returns the first real frontier settled
// (-1: none; then every reachable cell is settled, in order, in b_.settled).
int Search::dijkstra(double min_clearance_m, bool help_pass, int min_cluster_cells) {
  b_.parent.assign(n_, -1);
  b_.cost.assign(n_, std::numeric_limits<float>::infinity());
  std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>, std::greater<>>
      open;
  b_.settled.clear();
  const auto s = static_cast<std::size_t>(start_local_);
  b_.parent[s] = start_local_;
  b_.cost[s] = 0.0F;
  open.emplace(0.0F, start_local_);
  reachable_frontier_cells_ = 0;
  const double wall_m = p_.e.path_wall_distance_m;
  while (!open.empty()) {
    const auto [cost, cur] = open.top();
    open.pop();
    if (cost > b_.cost[static_cast<std::size_t>(cur)]) continue;
    b_.settled.push_back(cur);
    const GridIndex c = global(cur);
    const Vec2 c_map = grid_.centre_of(c);
    if ((c_map - start_map_).norm() >= p_.e.frontier_min_distance_m && real_frontier(c.ix, c.iy) &&
        (min_cluster_cells <= 1 || cluster_at_least(c.ix, c.iy, min_cluster_cells))) {
      // A target pass skips the given-up targets, a help pass the ones not to ask for.
      if (!near_any(help_pass ? asked_ : blacklist_, c_map)) {
        ++reachable_frontier_cells_;
        return cur;
      }
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = c.ix + dx, ny = c.iy + dy;
        if ((dx == 0 && dy == 0) || !in_box(nx, ny)) continue;
        const int nl = static_cast<int>(local(nx, ny));
        const GridIndex ni{nx, ny};
        if (grid_.at(ni) != CellState::kFree) continue;
        const double clear = static_cast<double>(b_.clearance[static_cast<std::size_t>(nl)]);
        const bool near_start = (grid_.centre_of(ni) - start_map_).norm() < min_clearance_m;
        if (!near_start && clear < min_clearance_m) continue;
        const double penalty =
            1.0 + p_.e.path_wall_penalty * std::max(0.0, 1.0 - std::min(clear, wall_m) / wall_m);
        const float next = cost + static_cast<float>((dx != 0 && dy != 0 ? 1.4142 : 1.0) * penalty);
        if (next >= b_.cost[static_cast<std::size_t>(nl)]) continue;
        b_.cost[static_cast<std::size_t>(nl)] = next;
        b_.parent[static_cast<std::size_t>(nl)] = cur;
        open.emplace(next, nl);
      }
    }
  }
  return -1;
}

bool Search::near_any(const std::vector<Vec2>& places, const Vec2& p_map) const {
  return std::any_of(places.begin(), places.end(),
                     [&](const Vec2& b) { return (b - p_map).norm() < p_.e.blacklist_radius_m; });
}

// P may show a passage narrower than it is (drift doubles walls): the nearest frontier worth a
// person's help in a straight line (-1: only leftovers too small for that).
int Search::nearest_in_line(int help_cells) {
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int iy = lo_.iy; iy <= hi_.iy; ++iy) {
    for (int ix = lo_.ix; ix <= hi_.ix; ++ix) {
      const double d = (grid_.centre_of(GridIndex{ix, iy}) - start_map_).norm();
      if (d >= best || !real_frontier(ix, iy) || !cluster_at_least(ix, iy, help_cells) ||
          near_any(asked_, grid_.centre_of(GridIndex{ix, iy}))) {
        continue;
      }
      best = d;
      target = static_cast<int>(local(ix, iy));
    }
  }
  return target;
}

// Of the cells reached with the planning clearance, the one nearest to `frontier` where the
// robot can stand with its front short of the stop distance from any obstacle and see the
// frontier once it faces it (at least view_min_m away: from nearer, the frontier lies beside
// or behind the camera and a look says nothing; -1: none).
int Search::approach_cell(const Vec2& frontier) const {
  const double stand_m = p_.half_length_m + p_.stop_distance_m;
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const int cell_local : b_.reached) {
    if (static_cast<double>(b_.clearance[static_cast<std::size_t>(cell_local)]) < stand_m) continue;
    const double d = (grid_.centre_of(global(cell_local)) - frontier).norm();
    if (d >= p_.view_min_m && d < best) best = d, target = cell_local;
  }
  return target;
}

// Waypoints every ~path_waypoint_spacing_m along the cell path, from the robot to `target`.
void Search::extract_path(int target, std::vector<Vec2>& path) const {
  path.clear();
  for (int cur = target; cur != start_local_; cur = b_.parent[static_cast<std::size_t>(cur)]) {
    path.push_back(grid_.centre_of(global(cur)));
  }
  std::reverse(path.begin(), path.end());
  const std::size_t stride = std::max<std::size_t>(
      1, static_cast<std::size_t>(p_.e.path_waypoint_spacing_m / grid_.cell_m()));
  std::size_t kept = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if ((i + 1) % stride == 0 || i + 1 == path.size()) path[kept++] = path[i];
  }
  path.resize(kept);
}

FrontierTarget Search::run(const Pose2& pose_map) {
  FrontierTarget result;
  compute_clearance();
  const auto start = grid_.index_of(pose_map.position());
  if (!start || !in_box(start->ix, start->iy)) return result;
  start_local_ = static_cast<int>(local(start->ix, start->iy));
  start_map_ = pose_map.position();
  // A first pass keeps a comfortable distance from walls (paths through the middle); the second
  // allows the planning clearance itself.
  int target = dijkstra(p_.planning_clearance_m + p_.e.path_comfort_margin_m, false, 1);
  if (target < 0) target = dijkstra(p_.planning_clearance_m, false, 1);
  result.reachable_frontier_cells = reachable_frontier_cells_;
  result.real_frontier = target >= 0;
  if (target < 0) {
    // Nothing the planner's clearance reaches: is a frontier worth a person's help left (a
    // cluster at least help_frontier_min_m long)? The nearest the robot's body reaches over
    // free cells first (through a gap narrower than the planner's clearance: the tunnel
    // entrance), else the nearest in a straight line; without one: done (Line 2).
    b_.reached = b_.settled;
    const int help_cells =
        std::max(1, static_cast<int>(std::ceil(p_.e.help_frontier_min_m / grid_.cell_m())));
    target = dijkstra(p_.half_width_m + p_.e.body_clearance_margin_m, true, help_cells);
    if (target < 0) target = nearest_in_line(help_cells);
    result.real_frontier = target >= 0;
    result.reachable_frontier_cells = 0;
    if (target < 0) return result;
    const Vec2 frontier = grid_.centre_of(global(target));
    result.frontier_map = frontier;
    target = approach_cell(frontier);
    if (target < 0) return result;
    result.approach_found = true;
    result.approach_map = grid_.centre_of(global(target));
    // The path to the approach cell over the cells reached with the planning clearance.
    dijkstra(p_.planning_clearance_m, false, 1);  // reaches no frontier: settles every cell
    const GridIndex a = *grid_.index_of(result.approach_map);
    const int al = static_cast<int>(local(a.ix, a.iy));
    if (b_.parent[static_cast<std::size_t>(al)] < 0) return result;
    target = al;
  }
  result.found = !result.approach_found;
  result.target_map = grid_.centre_of(global(target));
  extract_path(target, result.path_map);
  return result;
}

}  // namespace

double frontier_view_min_m(const Config& config) {
  // A frontier cell's 5 x 5 window (two cells each side) inside the camera's horizontal field of
  // view, ahead of the camera.
  constexpr double kWindowHalfCells = 2.0;
  return config.camera.extrinsics.x_m +
         kWindowHalfCells * config.explorer.grid_cell_m / std::tan(0.5 * config.camera.hfov_rad);
}

FrontierTarget choose_frontier(const ExploredGrid& grid, const Pose2& pose_map,
                               const Config& config, const FrontierMemory& memory,
                               FrontierSearchBuffers& buffers, bool& retry) {
  retry = false;
  std::vector<Vec2>& targets = buffers.skip_targets;
  std::vector<Vec2>& help = buffers.skip_help;
  // Targets: neither given up nor held from here; help: neither given up nor asked for already.
  targets.assign(memory.given_up.begin(), memory.given_up.end());
  targets.insert(targets.end(), memory.held.begin(), memory.held.end());
  help.assign(memory.given_up.begin(), memory.given_up.end());
  help.insert(help.end(), memory.asked.begin(), memory.asked.end());
  FrontierTarget first = find_frontier(grid, pose_map, config, targets, help, buffers);
  if (first.real_frontier) return first;
  // Nothing fresh and nothing to ask for. A target given up because its trip failed on the way
  // (held by the safety filter, no progress, timed out) may still be reachable and unseen: done
  // only once each such target was set out for again and failed, or looked at from where the
  // camera sees it. (willow_garage_2010 ended `done` at 2.2 % with most of the building unseen.)
  targets.assign(memory.looked.begin(), memory.looked.end());
  targets.insert(targets.end(), memory.retried.begin(), memory.retried.end());
  targets.insert(targets.end(), memory.held.begin(), memory.held.end());
  help.assign(targets.begin(), targets.end());
  help.insert(help.end(), memory.asked.begin(), memory.asked.end());
  FrontierTarget again = find_frontier(grid, pose_map, config, targets, help, buffers);
  if (!again.found) return first;  // done (first.real_frontier is false)
  retry = true;
  return again;
}

FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map,
                             FrontierSearchBuffers& buffers) {
  return find_frontier(grid, pose_map, config, blacklist_map, {}, buffers);
}

FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map,
                             const std::vector<Vec2>& asked_map, FrontierSearchBuffers& buffers) {
  if (grid.empty() || grid.touched_min().ix > grid.touched_max().ix) return {};
  const GridIndex lo{std::max(0, grid.touched_min().ix - 1),
                     std::max(0, grid.touched_min().iy - 1)};
  const GridIndex hi{std::min(grid.width() - 1, grid.touched_max().ix + 1),
                     std::min(grid.height() - 1, grid.touched_max().iy + 1)};
  const Params params(config);
  Search search(grid, params, blacklist_map, asked_map, buffers, lo, hi);
  return search.run(pose_map);
}

FrontierTarget find_frontier(const ExploredGrid& grid, const Pose2& pose_map, const Config& config,
                             const std::vector<Vec2>& blacklist_map) {
  FrontierSearchBuffers buffers;
  return find_frontier(grid, pose_map, config, blacklist_map, buffers);
}

}  // namespace rb5
