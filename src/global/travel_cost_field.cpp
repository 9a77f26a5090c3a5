// Dijkstra travel costs over the explored grid (see travel_cost_field.hpp).
#include "global/travel_cost_field.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace rb5 {

namespace {
// Reserved once: the queue of a search over a large building stays within it, so steady-state
// searches do not allocate.
constexpr std::size_t kReservedQueue = std::size_t{1} << 16;
constexpr std::size_t kReservedSettled = std::size_t{1} << 18;
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
constexpr double kStepLength[8] = {1, 1, 1, 1, 1.41421356, 1.41421356, 1.41421356, 1.41421356};
}  // namespace

TravelCostField::TravelCostField() {
  heap_.reserve(kReservedQueue);
  settled_.reserve(kReservedSettled);
}

double TravelCostField::avoid_weight(const GridIndex& i) const {
  if (params_.avoid_map.empty()) return 0.0;
  const Vec2 c = grid_->centre_of(i);
  const double r2 = params_.avoid_radius_m * params_.avoid_radius_m;
  double w = 0.0;
  for (const auto& [place, weight] : params_.avoid_map) {
    if ((place - c).squaredNorm() <= r2) w += weight;
  }
  return w;
}

bool TravelCostField::passable(const GridIndex& i) const {
  if (!grid_->inside_bounds(i) || grid_->at(i) != CellState::kFree) return false;
  if (clearance_->clearance_m(i) >= params_.min_clearance_m) return true;
  return (grid_->centre_of(i) - start_map_).norm() <= params_.start_free_radius_m;
}

bool TravelCostField::begin(const ExploredGrid& grid, const ClearanceMap& clearance,
                            const Vec2& start_map, const TravelCostParams& params) {
  grid_ = &grid;
  clearance_ = &clearance;
  params_ = params;
  start_map_ = start_map;
  heap_.clear();
  settled_.clear();
  frontier_cost_ = 0.0;
  const std::size_t n =
      static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
  if (grid.width() != width_ || grid.height() != height_ || stamp_.size() != n) {
    width_ = grid.width();
    height_ = grid.height();
    stamp_.reset(n);
    cost_.reset(n);
    base_ = 0;
  }
  if (base_ >= std::numeric_limits<std::uint32_t>::max() - 4) {
    stamp_.reset(n);
    base_ = 0;
  }
  base_ += 2;
  const auto start = grid.index_of(start_map);
  // The robot may stand on a cell P has not marked free (the footprint marking lags a tick).
  if (!start || grid.at(*start) == CellState::kOccupied) return false;
  stamp_[flat(*start)] = base_;
  cost_[flat(*start)] = 0.0F;
  heap_.emplace_back(0.0F, static_cast<std::int32_t>(flat(*start)));
  return true;
}

bool TravelCostField::next(GridIndex& cell, double& cost_out) {
  const auto later = [](const std::pair<float, std::int32_t>& a,
                        const std::pair<float, std::int32_t>& b) { return a.first > b.first; };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [c, id] = heap_.back();
    heap_.pop_back();
    const auto k = static_cast<std::size_t>(id);
    if (stamp_[k] != base_ || c > cost_[k]) continue;  // settled already, or a stale entry
    stamp_[k] = base_ + 1;
    const GridIndex here{id % width_, id / width_};
    settled_.push_back(here);
    frontier_cost_ = static_cast<double>(c);
    for (int d = 0; d < 8; ++d) {
      const GridIndex j{here.ix + kDx[d], here.iy + kDy[d]};
      if (!passable(j)) continue;
      const std::size_t jk = flat(j);
      if (stamp_[jk] == base_ + 1) continue;
      // Weighted up under the preferred clearance: the middle of a corridor is cheaper.
      const double clear = clearance_->clearance_m(j);
      const double shortfall = params_.prefer_clearance_m > 0.0
                                   ? std::max(0.0, 1.0 - clear / params_.prefer_clearance_m)
                                   : 0.0;
      const double step = grid_->cell_m() * kStepLength[d] *
                          (1.0 + params_.centre_weight * shortfall + avoid_weight(j));
      const auto next_cost = static_cast<float>(static_cast<double>(c) + step);
      if (stamp_[jk] == base_ && next_cost >= cost_[jk]) continue;
      stamp_[jk] = base_;
      cost_[jk] = next_cost;
      heap_.emplace_back(next_cost, static_cast<std::int32_t>(jk));
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
    cell = here;
    cost_out = static_cast<double>(c);
    return true;
  }
  return false;
}

void TravelCostField::run_to_end() {
  GridIndex cell;
  double c = 0.0;
  while (next(cell, c)) {
  }
}

bool TravelCostField::reached(const GridIndex& i) const {
  if (i.ix < 0 || i.iy < 0 || i.ix >= width_ || i.iy >= height_) return false;
  const std::uint32_t s = stamp_[flat(i)];
  return s == base_ || s == base_ + 1;
}

double TravelCostField::cost(const GridIndex& i) const {
  return reached(i) ? static_cast<double>(cost_[flat(i)]) : std::numeric_limits<double>::infinity();
}

bool TravelCostField::path_to(const GridIndex& goal, std::vector<Vec2>& path_map) const {
  path_map.clear();
  if (grid_ == nullptr || !reached(goal)) return false;
  // Down the costs: each reached cell's cost came from a cheaper reached neighbour, so the
  // descent ends at the start (cost 0) in at most as many steps as cells.
  GridIndex here = goal;
  path_map.push_back(grid_->centre_of(here));
  for (std::size_t guard = 0; cost_[flat(here)] > 0.0F && guard < stamp_.size(); ++guard) {
    GridIndex best = here;
    float best_cost = cost_[flat(here)];
    for (int d = 0; d < 8; ++d) {
      const GridIndex j{here.ix + kDx[d], here.iy + kDy[d]};
      if (!reached(j) || cost_[flat(j)] >= best_cost) continue;
      best = j;
      best_cost = cost_[flat(j)];
    }
    if (best == here) return false;  // cannot happen with consistent costs; never loop
    here = best;
    path_map.push_back(grid_->centre_of(here));
  }
  std::reverse(path_map.begin(), path_map.end());
  return true;
}

}  // namespace rb5
