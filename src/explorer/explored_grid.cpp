// The explored region P (Algorithm 1 Line 10) as a map-frame grid.
#include "explorer/explored_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/polygon.hpp"

namespace rb5 {

ExploredGrid::ExploredGrid(const Vec2& centre_map, double size_m, double cell_m) {
  if (!(cell_m > 0.0) || !(size_m >= cell_m) || !centre_map.allFinite() || !std::isfinite(size_m)) {
    throw std::invalid_argument("ExploredGrid: cell and size must be finite, 0 < cell <= size");
  }
  cell_m_ = cell_m;
  width_ = height_ = static_cast<int>(std::ceil(size_m / cell_m));
  origin_map_ = centre_map - Vec2::Constant(0.5 * width_ * cell_m);
  cells_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_),
                CellState::kUnknown);
  cell_epoch_.assign(cells_.size(), 0);
  changed_.reserve(kMaxChangedCells);
}

std::optional<GridIndex> ExploredGrid::index_of(const Vec2& p_map) const {
  if (empty() || !p_map.allFinite()) return std::nullopt;
  const Vec2 q = (p_map - origin_map_) / cell_m_;
  if (q.x() < 0.0 || q.y() < 0.0 || q.x() >= width_ || q.y() >= height_) return std::nullopt;
  return GridIndex{static_cast<int>(q.x()), static_cast<int>(q.y())};
}

Vec2 ExploredGrid::centre_of(const GridIndex& i) const {
  return origin_map_ + cell_m_ * Vec2(i.ix + 0.5, i.iy + 0.5);
}

CellState ExploredGrid::at(const Vec2& p_map) const {
  const auto i = index_of(p_map);
  return i ? at(*i) : CellState::kUnknown;
}

bool ExploredGrid::inside_bounds(const GridIndex& i) const {
  return i.ix >= 0 && i.iy >= 0 && i.ix < width_ && i.iy < height_;
}

bool ExploredGrid::inside_boundary(const GridIndex& i) const {
  return in_boundary_.empty() || in_boundary_[flat(i)] == kInsideV;
}

bool ExploredGrid::inside_frontier_zone(const GridIndex& i) const {
  return in_boundary_.empty() || in_boundary_[flat(i)] != kOutside;
}

void ExploredGrid::touch(const GridIndex& i) {
  if (touched_min_.ix > touched_max_.ix) {
    touched_min_ = touched_max_ = i;
    return;
  }
  touched_min_ = {std::min(touched_min_.ix, i.ix), std::min(touched_min_.iy, i.iy)};
  touched_max_ = {std::max(touched_max_.ix, i.ix), std::max(touched_max_.iy, i.iy)};
}

double ExploredGrid::set_free(const GridIndex& i) {
  cell_epoch_[flat(i)] = epoch_;
  CellState& c = cells_[flat(i)];
  if (c != CellState::kUnknown) return 0.0;
  c = CellState::kFree;
  ++free_cells_;
  log_change(i);
  if (in_boundary_.empty()) {
    last_gain_in_boundary_m2_ += cell_m_ * cell_m_;
  } else if (in_boundary_[flat(i)] == kInsideV) {
    ++free_in_boundary_;
    last_gain_in_boundary_m2_ += cell_m_ * cell_m_;
  }
  touch(i);
  return cell_m_ * cell_m_;
}

void ExploredGrid::clear_occupied(const GridIndex& i) {
  CellState& c = cells_[flat(i)];
  if (c != CellState::kOccupied) return;
  c = CellState::kFree;
  ++free_cells_;
  log_change(i);
  if (!in_boundary_.empty() && in_boundary_[flat(i)] == kInsideV) {
    --occupied_in_boundary_;
    ++free_in_boundary_;
  }
}

void ExploredGrid::set_clearing(double from_m, double short_m) {
  if (!(from_m >= 0.0) || !(short_m >= 0.0) || !std::isfinite(short_m)) {
    throw std::invalid_argument("ExploredGrid::set_clearing: distances must be >= 0");
  }
  clear_from_m_ = from_m;
  clear_short_m_ = short_m;
}

void ExploredGrid::mark_footprint_free(const Pose2& pose_map, double half_length_m,
                                       double half_width_m) {
  if (empty()) return;
  const double r = std::hypot(half_length_m, half_width_m);
  const auto lo = index_of(pose_map.position() - Vec2::Constant(r));
  const auto hi = index_of(pose_map.position() + Vec2::Constant(r));
  if (!lo || !hi) return;  // near the grid's edge: nothing is marked
  for (int iy = lo->iy; iy <= hi->iy; ++iy) {
    for (int ix = lo->ix; ix <= hi->ix; ++ix) {
      const GridIndex i{ix, iy};
      const Vec2 q = pose_map.to_child(centre_of(i));
      if (std::abs(q.x()) > half_length_m || std::abs(q.y()) > half_width_m) continue;
      set_free(i);  // also refreshes an occupied cell's epoch: the robot stands there
    }
  }
}

double ExploredGrid::mark_scan(const Scan& scan, const Pose2& pose_map) {
  if (empty()) throw std::logic_error("ExploredGrid::mark_scan on an empty grid");
  const FreeSpaceProfile& profile = scan.free_space;
  last_gain_in_boundary_m2_ = 0.0;
  if (profile.size() == 0) return 0.0;
  const double limit = scan.range_limit_m > 0.0
                           ? scan.range_limit_m
                           : *std::max_element(profile.range_m.begin(), profile.range_m.end());
  const Vec2 origin_map = pose_map.to_parent(profile.origin_base);
  // Rays no farther apart than half a cell at the range limit; a group of bins takes its
  // nearest range, so free space is never over-claimed.
  const std::size_t stride = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(0.5 * cell_m_ / std::max(1e-9, profile.bearing_step_rad * limit)));
  const double step = 0.5 * cell_m_;
  double gained = 0.0;
  for (std::size_t k0 = 0; k0 < profile.size(); k0 += stride) {
    const std::size_t k1 = std::min(profile.size(), k0 + stride);
    double range = limit;
    bool observed = true;
    for (std::size_t k = k0; k < k1; ++k) {
      range = std::min(range, profile.range_m[k]);
      observed = observed && profile.observed[k];
    }
    if (!observed || !std::isfinite(range)) continue;  // blind bins are never free
    const double bearing =
        profile.bearing_min_rad + 0.5 * static_cast<double>(k0 + k1) * profile.bearing_step_rad;
    const Vec2 dir(std::cos(pose_map.yaw_rad + bearing), std::sin(pose_map.yaw_rad + bearing));
    // Clearing needs the whole cell seen through, not a ray grazing an obstacle's edge in it
    // (a wall corner): the nearest range over the bins within a cell's width of the ray, at the
    // nearest clearing distance, and no blind bin among them.
    double clear_to = -1.0;
    if (std::isfinite(clear_from_m_)) {
      const auto window = static_cast<std::size_t>(
          std::ceil(std::atan2(0.75 * cell_m_, std::max(clear_from_m_, cell_m_)) /
                    std::max(1e-9, profile.bearing_step_rad)));
      const std::size_t j0 = k0 > window ? k0 - window : 0;
      const std::size_t j1 = std::min(profile.size(), k1 + window);
      double nearest = range;
      bool all_observed = true;
      for (std::size_t j = j0; j < j1; ++j) {
        nearest = std::min(nearest, profile.range_m[j]);
        all_observed = all_observed && profile.observed[j];
      }
      if (all_observed) clear_to = nearest - clear_short_m_;
    }
    // Free up to half a cell short of the obstacle (its own cell is marked occupied below).
    for (double t = 0.0; t <= range - step; t += step) {
      if (const auto i = index_of(origin_map + t * dir)) {
        if (t >= clear_from_m_ && t <= clear_to) clear_occupied(*i);
        gained += set_free(*i);
      }
    }
  }
  for (const ScanPoint& p : scan.points) {
    if (const auto i = index_of(pose_map.to_parent(p.point_base))) {
      cell_epoch_[flat(*i)] = epoch_;
      CellState& c = cells_[flat(*i)];
      if (c == CellState::kOccupied) continue;
      if (c == CellState::kFree) {
        --free_cells_;
        if (!in_boundary_.empty() && in_boundary_[flat(*i)] == kInsideV) --free_in_boundary_;
      }
      c = CellState::kOccupied;
      if (!in_boundary_.empty() && in_boundary_[flat(*i)] == kInsideV) ++occupied_in_boundary_;
      touch(*i);
      log_change(*i);
    }
  }
  return gained;
}

void ExploredGrid::set_boundary(const std::vector<Vec2>& polygon_map, double frontier_tolerance_m) {
  if (!std::isfinite(frontier_tolerance_m) || frontier_tolerance_m < 0.0) {
    throw std::invalid_argument(
        "explorer boundary: the frontier tolerance must be finite and >= 0");
  }
  boundary_ = polygon_map;
  in_boundary_.clear();
  changed_overflow_ = true;  // the frontier zone moved: incremental consumers rebuild
  boundary_cells_ = free_in_boundary_ = occupied_in_boundary_ = 0;
  if (polygon_map.empty() || empty()) return;
  if (polygon_map.size() < 3) {
    throw std::invalid_argument("explorer boundary: a polygon needs at least 3 vertices");
  }
  for (const Vec2& v : polygon_map) {
    if (!v.allFinite()) throw std::invalid_argument("explorer boundary: non-finite vertex");
  }
  in_boundary_.assign(cells_.size(), kOutside);
  const double tolerance2 = frontier_tolerance_m * frontier_tolerance_m;
  Vec2 lo = polygon_map.front(), hi = polygon_map.front();
  for (const Vec2& v : polygon_map) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  lo.array() -= frontier_tolerance_m;
  hi.array() += frontier_tolerance_m;
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const GridIndex i{ix, iy};
      const Vec2 c = centre_of(i);
      if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
      if (point_in_polygon(polygon_map, c)) {
        in_boundary_[flat(i)] = kInsideV;
        ++boundary_cells_;
        if (cells_[flat(i)] == CellState::kFree) ++free_in_boundary_;
        if (cells_[flat(i)] == CellState::kOccupied) ++occupied_in_boundary_;
      } else if (tolerance2 > 0.0) {
        for (std::size_t k = 0, j = polygon_map.size() - 1; k < polygon_map.size(); j = k++) {
          if (squared_distance_to_segment(c, polygon_map[j], polygon_map[k]) <= tolerance2) {
            in_boundary_[flat(i)] = kToleranceBand;
            break;
          }
        }
      }
    }
  }
}

void ExploredGrid::set_cell(const GridIndex& i, CellState state) {
  if (!inside_bounds(i)) {
    throw std::out_of_range("ExploredGrid::set_cell: cell (" + std::to_string(i.ix) + ", " +
                            std::to_string(i.iy) + ") is outside the " + std::to_string(width_) +
                            " x " + std::to_string(height_) + " grid");
  }
  CellState& c = cells_[flat(i)];
  if (c == state) return;
  const bool in_v = !in_boundary_.empty() && in_boundary_[flat(i)] == kInsideV;
  if (c == CellState::kFree) --free_cells_, free_in_boundary_ -= in_v ? 1 : 0;
  if (c == CellState::kOccupied && in_v) --occupied_in_boundary_;
  c = state;
  if (c == CellState::kFree) ++free_cells_, free_in_boundary_ += in_v ? 1 : 0;
  if (c == CellState::kOccupied && in_v) ++occupied_in_boundary_;
  cell_epoch_[flat(i)] = epoch_;
  touch(i);
  log_change(i);
}

double ExploredGrid::explored_area_m2() const {
  return static_cast<double>(free_cells_) * cell_m_ * cell_m_;
}

double ExploredGrid::boundary_coverage() const {
  if (boundary_.empty() || boundary_cells_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t free_able = boundary_cells_ - std::min(boundary_cells_, occupied_in_boundary_);
  return free_able == 0 ? 1.0
                        : static_cast<double>(free_in_boundary_) / static_cast<double>(free_able);
}

bool ExploredGrid::is_frontier(const GridIndex& i) const {
  if (!inside_bounds(i) || at(i) != CellState::kFree || !inside_frontier_zone(i)) return false;
  constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
  for (int n = 0; n < 4; ++n) {
    const GridIndex j{i.ix + kDx[n], i.iy + kDy[n]};
    if (inside_bounds(j) && at(j) == CellState::kUnknown && inside_frontier_zone(j)) return true;
  }
  return false;
}

}  // namespace rb5
