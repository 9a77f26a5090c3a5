// Small hand-made height grids for the simulator tests.
#pragma once

#include "sim/height_grid.hpp"

namespace rb5::sim::testing {

/// An empty floor of [x0, x1] x [y0, y1] metres at `res` metres per cell.
inline HeightGrid empty_grid(double x0, double y0, double x1, double y1, double res = 0.05) {
  HeightGrid g;
  g.resolution_m = res;
  g.origin_map = {x0, y0};
  g.resize(static_cast<int>(std::lround((x1 - x0) / res)),
           static_cast<int>(std::lround((y1 - y0) / res)));
  return g;
}

/// Raises the cells whose centres lie in [x0, x1] x [y0, y1] to `height_m`.
inline void add_box(HeightGrid& g, double x0, double y0, double x1, double y1, double height_m) {
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const Vec2 c = g.centre_of(ix, iy);
      if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) {
        g.height_m[g.index(ix, iy)] = static_cast<float>(height_m);
      }
    }
  }
}

}  // namespace rb5::sim::testing
