// Capped Euclidean distance transform of the explored grid, updated in windows.
#include "global/clearance_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb5 {

namespace {

// Reserved up front: a frame's window (the view's reach plus twice the cap) fits, so the
// steady-state update does not allocate.
constexpr std::size_t kReservedWindowCells = 300 * 300;
constexpr std::size_t kReservedLine = 4096;
constexpr double kFar = 1e20;  // "no obstacle" in the 1D transform

// Felzenszwalb-Huttenlocher: d[q] = min_p (q - p)^2 + f[p], the lower envelope of parabolas.
// z[0] = -kFar stops the back-tracking: every s is above it (|f| <= kFar).
void distance_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kFar;
  z[1] = kFar;
  const auto intersection = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = intersection(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersection(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

ClearanceMap::ClearanceMap(double cap_m) : cap_m_(cap_m), cap_cells_(0) {
  if (!std::isfinite(cap_m) || !(cap_m > 0.0)) {
    throw std::invalid_argument("ClearanceMap: cap_m must be finite and > 0, got " +
                                std::to_string(cap_m));
  }
  squared_.reserve(kReservedWindowCells);
  line_f_.reserve(kReservedLine);
  line_d_.reserve(kReservedLine);
  line_z_.reserve(kReservedLine + 1);
  line_v_.reserve(kReservedLine);
}

bool ClearanceMap::same_geometry(const ExploredGrid& grid) const {
  return grid.width() == width_ && grid.height() == height_ && grid.cell_m() == cell_m_ &&
         grid.origin_map() == origin_map_;
}

double ClearanceMap::clearance_m(const GridIndex& i) const {
  if (i.ix < 0 || i.iy < 0 || i.ix >= width_ || i.iy >= height_) return cap_m_;
  return cap_m_ - static_cast<double>(closeness_m_[flat(i)]);
}

void ClearanceMap::update(const ExploredGrid& grid) {
  last_window_cells_ = 0;
  if (grid.empty()) return;
  const bool fresh = !same_geometry(grid);
  if (fresh) {
    width_ = grid.width();
    height_ = grid.height();
    cell_m_ = grid.cell_m();
    origin_map_ = grid.origin_map();
    cap_cells_ = static_cast<int>(std::ceil(cap_m_ / cell_m_)) + 1;
    closeness_m_.reset(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  }
  GridIndex lo{width_, height_}, hi{-1, -1};
  if (fresh || rebuild_pending_ || grid.changed_overflow()) {
    rebuild_pending_ = false;
    if (grid.touched_min().ix > grid.touched_max().ix) return;
    lo = grid.touched_min();
    hi = grid.touched_max();
  } else {
    // Only cells whose occupancy flipped move distances (a newly seen free cell does not).
    for (const GridIndex& c : grid.changed_cells()) {
      const bool was_occupied = closeness_m_[flat(c)] == static_cast<float>(cap_m_);
      const bool occupied = grid.at(c) == CellState::kOccupied;
      if (was_occupied == occupied) continue;
      lo = {std::min(lo.ix, c.ix), std::min(lo.iy, c.iy)};
      hi = {std::max(hi.ix, c.ix), std::max(hi.iy, c.iy)};
    }
    if (hi.ix < 0) return;
  }
  // Distances change up to the cap around the flipped cells.
  lo = {std::max(0, lo.ix - cap_cells_), std::max(0, lo.iy - cap_cells_)};
  hi = {std::min(width_ - 1, hi.ix + cap_cells_), std::min(height_ - 1, hi.iy + cap_cells_)};
  recompute(grid, lo, hi);
}

void ClearanceMap::recompute(const ExploredGrid& grid, GridIndex lo, GridIndex hi) {
  // The transform runs over the box widened by the cap: every occupied cell within the cap of
  // a box cell is inside it, so the box's capped distances are exact.
  const GridIndex elo{std::max(0, lo.ix - cap_cells_), std::max(0, lo.iy - cap_cells_)};
  const GridIndex ehi{std::min(width_ - 1, hi.ix + cap_cells_),
                      std::min(height_ - 1, hi.iy + cap_cells_)};
  const int w = ehi.ix - elo.ix + 1, h = ehi.iy - elo.iy + 1;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  last_window_cells_ =
      static_cast<std::size_t>(hi.ix - lo.ix + 1) * static_cast<std::size_t>(hi.iy - lo.iy + 1);
  squared_.resize(n);
  const auto line = static_cast<std::size_t>(std::max(w, h));
  line_f_.resize(line);
  line_d_.resize(line);
  line_z_.resize(line + 1);
  line_v_.resize(line);
  const auto at = [&](int x, int y) -> float& {
    return squared_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                    static_cast<std::size_t>(x)];
  };
  // Columns: squared distance along y to the nearest occupied cell in the column.
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) {
      line_f_[static_cast<std::size_t>(y)] =
          grid.at(GridIndex{elo.ix + x, elo.iy + y}) == CellState::kOccupied ? 0.0 : kFar;
    }
    distance_1d(line_f_.data(), h, line_d_.data(), line_v_.data(), line_z_.data());
    for (int y = 0; y < h; ++y) {
      at(x, y) = static_cast<float>(line_d_[static_cast<std::size_t>(y)]);
    }
  }
  // Rows: combine; write back the inner box only.
  const double cap2 = (cap_m_ / cell_m_) * (cap_m_ / cell_m_);
  for (int y = lo.iy - elo.iy; y <= hi.iy - elo.iy; ++y) {
    for (int x = 0; x < w; ++x) {
      line_f_[static_cast<std::size_t>(x)] = static_cast<double>(at(x, y));
    }
    distance_1d(line_f_.data(), w, line_d_.data(), line_v_.data(), line_z_.data());
    for (int x = lo.ix - elo.ix; x <= hi.ix - elo.ix; ++x) {
      const double d2 = line_d_[static_cast<std::size_t>(x)];
      const double d_m = d2 >= cap2 ? cap_m_ : std::sqrt(d2) * cell_m_;
      closeness_m_[flat(GridIndex{elo.ix + x, elo.iy + y})] = static_cast<float>(cap_m_ - d_m);
    }
  }
}

}  // namespace rb5
