#include "sim/map_outside.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <deque>
#include <filesystem>

#include "common/polygon.hpp"
#include "sim/height_grid.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw WorldError(file + ": " + what);
}

Vec2 cell_centre(const OccupancyGrid& g, int ix, int iy) {
  return g.origin_map + Vec2((ix + 0.5) * g.resolution_m, (iy + 0.5) * g.resolution_m);
}

}  // namespace

std::size_t mask_outside_polygon(OccupancyGrid& grid, const std::vector<Vec2>& boundary_map) {
  if (boundary_map.size() < 3) return 0;
  std::size_t changed = 0;
  for (int iy = 0; iy < grid.height; ++iy) {
    for (int ix = 0; ix < grid.width; ++ix) {
      std::int8_t& v =
          grid.data[static_cast<std::size_t>(iy) * static_cast<std::size_t>(grid.width) +
                    static_cast<std::size_t>(ix)];
      if (v != -1 && !point_in_polygon(boundary_map, cell_centre(grid, ix, iy))) {
        v = -1;
        ++changed;
      }
    }
  }
  return changed;
}

std::size_t mask_outside_from_border(OccupancyGrid& grid, double gap_m) {
  const int w = grid.width, h = grid.height;
  const std::size_t n = grid.data.size();
  std::vector<std::uint8_t> wall(n, 0);
  for (std::size_t i = 0; i < n; ++i) wall[i] = grid.data[i] > 50 ? 1 : 0;
  const std::vector<float> to_wall = distance_to_mask_m(wall, w, h, grid.resolution_m);
  // The flood passes where a disc of diameter gap_m fits: narrower gaps in the outer wall hold.
  const double radius_m = 0.5 * gap_m;
  const auto index = [w](int ix, int iy) {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(w) +
           static_cast<std::size_t>(ix);
  };
  std::vector<std::uint8_t> outside(n, 0);
  std::deque<std::pair<int, int>> queue;
  const auto take = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= w || iy >= h) return;
    const std::size_t i = index(ix, iy);
    if (outside[i] || wall[i] || static_cast<double>(to_wall[i]) < radius_m) return;
    outside[i] = 1;
    queue.emplace_back(ix, iy);
  };
  for (int ix = 0; ix < w; ++ix) {
    take(ix, 0);
    take(ix, h - 1);
  }
  for (int iy = 0; iy < h; ++iy) {
    take(0, iy);
    take(w - 1, iy);
  }
  while (!queue.empty()) {
    const auto [ix, iy] = queue.front();
    queue.pop_front();
    take(ix + 1, iy);
    take(ix - 1, iy);
    take(ix, iy + 1);
    take(ix, iy - 1);
  }
  // Grow the flooded centres by the disc's radius: the free space up to the outer walls.
  const std::vector<float> to_outside = distance_to_mask_m(outside, w, h, grid.resolution_m);
  const double reach_m = radius_m + 0.5 * grid.resolution_m;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (grid.data[i] >= 0 && grid.data[i] <= 50 && static_cast<double>(to_outside[i]) <= reach_m) {
      grid.data[i] = -1;
      ++changed;
    }
  }
  return changed;
}

std::vector<Vec2> boundary_from_numbers(const std::vector<double>& xy) {
  if (xy.size() % 2 != 0 || xy.size() < 6) {
    throw WorldError("boundary: expected at least 3 points as X1,Y1,X2,Y2,X3,Y3,... (got " +
                     std::to_string(xy.size()) + " numbers)");
  }
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < xy.size(); i += 2) {
    if (!std::isfinite(xy[i]) || !std::isfinite(xy[i + 1])) {
      throw WorldError("boundary: point " + std::to_string(i / 2 + 1) + " is not finite");
    }
    out.emplace_back(xy[i], xy[i + 1]);
  }
  return out;
}

std::vector<Vec2> read_boundary_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "not a regular file");
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("not valid YAML: ") + e.what());
  }
  if (!doc.IsMap() || !doc["boundary"] || !doc["boundary"].IsSequence()) {
    fail(path, "expected 'boundary: [[x, y], ...]' (metres, map frame)");
  }
  std::vector<double> xy;
  for (std::size_t i = 0; i < doc["boundary"].size(); ++i) {
    const YAML::Node p = doc["boundary"][i];
    if (!p.IsSequence() || p.size() != 2) {
      fail(path, "boundary[" + std::to_string(i) + "]: expected [x, y]");
    }
    try {
      xy.push_back(p[0].as<double>());
      xy.push_back(p[1].as<double>());
    } catch (const YAML::Exception&) {
      fail(path, "boundary[" + std::to_string(i) + "]: not a number");
    }
  }
  try {
    return boundary_from_numbers(xy);
  } catch (const WorldError& e) {
    fail(path, e.what());
  }
}

}  // namespace rb5::sim
