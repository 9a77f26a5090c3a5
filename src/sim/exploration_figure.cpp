#include "sim/exploration_figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "control/guiding_vector_field.hpp"
#include "sim/simulation.hpp"

namespace rb5::sim {

namespace {

constexpr double kInsetPx = 300.0;
constexpr double kInsetWindowM = 6.0;
constexpr double kMarginPx = 40.0;
constexpr double kHeaderPx = 56.0;

struct Layout {
  double scale_px_per_m = 20.0;
  Vec2 lo_map = Vec2::Zero();  ///< map-frame corner shown at the bottom-left of the main panel
  double map_w_px = 0.0;
  double map_h_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  int insets = 0;
  int insets_per_row = 1;
};

// The region worth drawing: the reachable free space and the trajectory, plus a margin.
void content_bounds(const Simulation& sim, Vec2& lo, Vec2& hi) {
  const HeightGrid& g = sim.world().grid;
  lo = Vec2::Constant(1e18);
  hi = Vec2::Constant(-1e18);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (!sim.reachable().free[g.index(ix, iy)]) continue;
      const Vec2 c = g.centre_of(ix, iy);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
  }
  for (const TrajectorySample& s : sim.trajectory()) {
    lo = lo.cwiseMin(s.true_map.position());
    hi = hi.cwiseMax(s.true_map.position());
  }
  lo -= Vec2::Constant(1.5);
  hi += Vec2::Constant(1.5);
  lo = lo.cwiseMax(g.origin_map);
  hi = hi.cwiseMin(g.origin_map + Vec2(g.width_m(), g.height_extent_m()));
}

Layout make_layout(const Simulation& sim) {
  Layout l;
  Vec2 lo, hi;
  content_bounds(sim, lo, hi);
  const Vec2 size = hi - lo;
  l.scale_px_per_m = std::clamp(1400.0 / std::max(size.x(), size.y()), 4.0, 40.0);
  l.lo_map = lo;
  l.map_w_px = size.x() * l.scale_px_per_m;
  l.map_h_px = size.y() * l.scale_px_per_m;
  l.insets = static_cast<int>(std::min<std::size_t>(sim.snapshots().size(), 8));
  const double content_w = std::max(l.map_w_px, 4.0 * (kInsetPx + 20.0));
  l.insets_per_row = std::max(1, static_cast<int>(content_w / (kInsetPx + 20.0)));
  const int rows = (l.insets + l.insets_per_row - 1) / l.insets_per_row;
  l.width_px = content_w + 2 * kMarginPx;
  l.height_px = kHeaderPx + l.map_h_px + 2 * kMarginPx + rows * (kInsetPx + 40.0) + 30.0;
  return l;
}

void set_rgb(cairo_t* cr, unsigned hex, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((hex >> 16) & 255) / 255.0, ((hex >> 8) & 255) / 255.0,
                        (hex & 255) / 255.0, alpha);
}

// The grid as an image, one pixel per cell (row 0 at the top = the highest map y).
cairo_surface_t* grid_image(const Simulation& sim) {
  const HeightGrid& g = sim.world().grid;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, g.width, g.height);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  const double clearance = sim.explorer_config_clearance();
  for (int iy = 0; iy < g.height; ++iy) {
    auto* row = reinterpret_cast<std::uint32_t*>(
        data + static_cast<std::ptrdiff_t>(g.height - 1 - iy) * stride);
    for (int ix = 0; ix < g.width; ++ix) {
      const std::size_t i = g.index(ix, iy);
      const double h = static_cast<double>(g.height_m[i]);
      std::uint32_t colour = 0xFFFFFF;
      if (g.unknown[i]) {
        colour = 0xB0B0B0;
      } else if (h >= clearance) {
        colour = 0x303030;
      } else if (h > 0.0) {
        colour = 0xE3C99A;
      } else if (sim.reachable().free[i] && sim.coverage_tracker().seen()[i]) {
        colour = 0xCFE6FF;
      } else if (sim.reachable().free[i]) {
        colour = 0xFFFFFF;
      } else {
        colour = 0xF2F2F2;
      }
      row[ix] = colour;
    }
  }
  cairo_surface_mark_dirty(img);
  return img;
}

// Map point -> page point in a panel with its own origin and scale (north up).
struct Panel {
  double x0_px, y0_px;  ///< page position of the panel's bottom-left corner
  double scale;         ///< px per m
  Vec2 lo_map;
  double w_px, h_px;
  double px(const Vec2& p) const { return x0_px + (p.x() - lo_map.x()) * scale; }
  double py(const Vec2& p) const { return y0_px - (p.y() - lo_map.y()) * scale; }
};

void draw_grid(cairo_t* cr, const Simulation& sim, cairo_surface_t* img, const Panel& panel) {
  const HeightGrid& g = sim.world().grid;
  cairo_save(cr);
  cairo_rectangle(cr, panel.x0_px, panel.y0_px - panel.h_px, panel.w_px, panel.h_px);
  cairo_clip(cr);
  // The image's top-left is the grid's top-left corner in the map.
  const Vec2 top_left(g.origin_map.x(), g.origin_map.y() + g.height_extent_m());
  cairo_translate(cr, panel.px(top_left), panel.py(top_left));
  const double s = panel.scale * g.resolution_m;
  cairo_scale(cr, s, s);
  cairo_set_source_surface(cr, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

void polyline(cairo_t* cr, const Panel& p, const std::vector<Vec2>& pts) {
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, p.px(pts[i]), p.py(pts[i]));
    } else {
      cairo_line_to(cr, p.px(pts[i]), p.py(pts[i]));
    }
  }
}

void footprint(cairo_t* cr, const Panel& p, const Pose2& pose, const RobotConfig& robot) {
  const double hl = 0.5 * robot.length_m, hw = 0.5 * robot.width_m;
  const std::vector<Vec2> corners = {pose.to_parent({hl, hw}), pose.to_parent({hl, -hw}),
                                     pose.to_parent({-hl, -hw}), pose.to_parent({-hl, hw}),
                                     pose.to_parent({hl, hw})};
  polyline(cr, p, corners);
  cairo_move_to(cr, p.px(pose.position()), p.py(pose.position()));
  const Vec2 nose = pose.to_parent({hl, 0.0});
  cairo_line_to(cr, p.px(nose), p.py(nose));
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size,
          unsigned colour = 0x000000) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  set_rgb(cr, colour);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

// The zero level set of phi over the panel (marching squares).
void draw_zero_set(cairo_t* cr, const Panel& p, const PathFunction& phi) {
  constexpr int n = 90;
  const double step = p.w_px / p.scale / n;
  std::vector<double> v(static_cast<std::size_t>((n + 1) * (n + 1)));
  const auto at = [&](int i, int j) -> double& {
    return v[static_cast<std::size_t>(j * (n + 1) + i)];
  };
  const auto pt = [&](int i, int j) {
    return Vec2(p.lo_map.x() + i * step, p.lo_map.y() + j * step);
  };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) at(i, j) = path_value(phi, pt(i, j));
  }
  const auto cross = [&](int i0, int j0, int i1, int j1) {
    const double a = at(i0, j0), b = at(i1, j1);
    const double t = a / (a - b);
    return Vec2(pt(i0, j0) + t * (pt(i1, j1) - pt(i0, j0)));
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      std::vector<Vec2> hits;
      if ((at(i, j) < 0) != (at(i + 1, j) < 0)) hits.push_back(cross(i, j, i + 1, j));
      if ((at(i + 1, j) < 0) != (at(i + 1, j + 1) < 0))
        hits.push_back(cross(i + 1, j, i + 1, j + 1));
      if ((at(i + 1, j + 1) < 0) != (at(i, j + 1) < 0))
        hits.push_back(cross(i + 1, j + 1, i, j + 1));
      if ((at(i, j + 1) < 0) != (at(i, j) < 0)) hits.push_back(cross(i, j + 1, i, j));
      for (std::size_t k = 0; k + 1 < hits.size(); k += 2) {
        cairo_move_to(cr, p.px(hits[k]), p.py(hits[k]));
        cairo_line_to(cr, p.px(hits[k + 1]), p.py(hits[k + 1]));
      }
    }
  }
}

void draw_inset(cairo_t* cr, const Simulation& sim, cairo_surface_t* img,
                const ObstacleSnapshot& snap, double x_px, double y_top_px, int number) {
  const RobotConfig& robot = sim.robot_config();
  const Vec2 centre = snap.true_map.to_parent({2.0, 0.0});
  Panel p{x_px,
          y_top_px + kInsetPx,
          kInsetPx / kInsetWindowM,
          centre - Vec2::Constant(0.5 * kInsetWindowM),
          kInsetPx,
          kInsetPx};
  draw_grid(cr, sim, img, p);
  cairo_save(cr);
  cairo_rectangle(cr, p.x0_px, y_top_px, p.w_px, p.h_px);
  cairo_clip(cr);
  // Guiding vector field of Eq. 4 (red arrows) and phi (cyan).
  if (snap.has_phi) {
    set_rgb(cr, 0xD03030, 0.8);
    cairo_set_line_width(cr, 1.0);
    constexpr int arrows = 12;
    for (int j = 0; j < arrows; ++j) {
      for (int i = 0; i < arrows; ++i) {
        const Vec2 q =
            p.lo_map + Vec2((i + 0.5) * kInsetWindowM / arrows, (j + 0.5) * kInsetWindowM / arrows);
        Vec2 f = guiding_vector(snap.phi, q, snap.direction_sign, snap.k_e);
        if (!(f.norm() > 1e-9) || !f.allFinite()) continue;
        f = f.normalized() * 0.35 * kInsetWindowM / arrows;
        const double x0 = p.px(q - 0.5 * f), y0 = p.py(q - 0.5 * f);
        const double x1 = p.px(q + 0.5 * f), y1 = p.py(q + 0.5 * f);
        cairo_move_to(cr, x0, y0);
        cairo_line_to(cr, x1, y1);
        const double a = std::atan2(y1 - y0, x1 - x0);
        cairo_move_to(cr, x1, y1);
        cairo_line_to(cr, x1 - 5 * std::cos(a - 0.5), y1 - 5 * std::sin(a - 0.5));
        cairo_move_to(cr, x1, y1);
        cairo_line_to(cr, x1 - 5 * std::cos(a + 0.5), y1 - 5 * std::sin(a + 0.5));
      }
    }
    cairo_stroke(cr);
    set_rgb(cr, 0x00B8D8);
    cairo_set_line_width(cr, 2.5);
    draw_zero_set(cr, p, snap.phi);
    cairo_stroke(cr);
  }
  // Scan points (small dots) and vertices (empty circles), anchored at the SLAM pose.
  const Pose2& sp = snap.scan_pose_map;
  set_rgb(cr, 0x505050);
  for (const ScanPoint& pt : snap.scan.points) {
    const Vec2 m = sp.to_parent(pt.point_base);
    cairo_rectangle(cr, p.px(m) - 1, p.py(m) - 1, 2, 2);
  }
  cairo_fill(cr);
  set_rgb(cr, 0xE00000);
  cairo_set_line_width(cr, 1.6);
  const auto circle = [&](const Vec2& base) {
    const Vec2 m = sp.to_parent(base);
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.px(m), p.py(m), 5.0, 0, 2 * std::numbers::pi);
  };
  for (const Obstacle& o : snap.scan.obstacles) {
    circle(o.right_vertex_base);
    circle(o.left_vertex_base);
    circle(o.nearest_vertex_base);
  }
  circle(snap.scan.fov_right_base);
  circle(snap.scan.fov_left_base);
  cairo_stroke(cr);
  // The robot (true pose).
  set_rgb(cr, 0x000000);
  cairo_set_line_width(cr, 1.5);
  footprint(cr, p, snap.true_map, robot);
  cairo_stroke(cr);
  cairo_restore(cr);
  set_rgb(cr, 0x000000);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, p.x0_px, y_top_px, p.w_px, p.h_px);
  cairo_stroke(cr);
  char label[160];
  std::snprintf(label, sizeof label, "(%d) %s, first seen at t = %.1f s", number,
                snap.obstacle.c_str(), snap.time_s);
  text(cr, x_px, y_top_px + kInsetPx + 16, label, 12);
}

void draw(cairo_t* cr, const Simulation& sim, const Layout& l) {
  set_rgb(cr, 0xFFFFFF);
  cairo_paint(cr);
  const RunMetrics& m = sim.metrics();
  char title[400];
  std::snprintf(title, sizeof title,
                "rb5 explore: %s   coverage %.1f %%   collisions %d   interventions %d   "
                "distance %.1f m   time %.0f s   planning %.1f Hz",
                m.world.c_str(), 100.0 * m.coverage, m.collisions, m.interventions, m.distance_m,
                m.sim_time_s, m.planning_rate_hz);
  text(cr, kMarginPx, 30, title, 16);
  text(cr, kMarginPx, 48,
       "red: true trajectory   dashed blue: SLAM pose   light blue: explored   magenta: "
       "human intervention (LoRa)   numbers: insets",
       11, 0x404040);
  cairo_surface_t* img = grid_image(sim);
  const Panel main{kMarginPx,        kHeaderPx + kMarginPx + l.map_h_px,
                   l.scale_px_per_m, l.lo_map,
                   l.map_w_px,       l.map_h_px};
  draw_grid(cr, sim, img, main);
  cairo_save(cr);
  cairo_rectangle(cr, main.x0_px, main.y0_px - main.h_px, main.w_px, main.h_px);
  cairo_clip(cr);
  // Boundary V and goal.
  if (!sim.world().boundary_map.empty()) {
    std::vector<Vec2> b = sim.world().boundary_map;
    b.push_back(b.front());
    set_rgb(cr, 0x2E8B57, 0.8);
    cairo_set_line_width(cr, 1.0);
    const double dash[] = {6.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
    polyline(cr, main, b);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  if (sim.world().goal) {
    set_rgb(cr, 0x2E8B57);
    cairo_set_line_width(cr, 2.0);
    cairo_arc(cr, main.px(sim.world().goal->centre_map), main.py(sim.world().goal->centre_map),
              sim.world().goal->radius_m * main.scale, 0, 2 * std::numbers::pi);
    cairo_stroke(cr);
  }
  // Trajectories: SLAM (dashed blue) and true (red).
  std::vector<Vec2> slam, truth;
  for (const TrajectorySample& s : sim.trajectory()) {
    slam.push_back(s.slam_map.position());
    truth.push_back(s.true_map.position());
  }
  set_rgb(cr, 0x2060D0, 0.9);
  cairo_set_line_width(cr, 1.5);
  const double dash[] = {5.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0);
  polyline(cr, main, slam);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  set_rgb(cr, 0xE00000);
  cairo_set_line_width(cr, 2.0);
  polyline(cr, main, truth);
  cairo_stroke(cr);
  // Start, end, interventions, snapshot markers.
  set_rgb(cr, 0x20A040);
  cairo_arc(cr, main.px(sim.world().start_map.position()),
            main.py(sim.world().start_map.position()), 6, 0, 2 * std::numbers::pi);
  cairo_fill(cr);
  set_rgb(cr, 0x000000);
  cairo_set_line_width(cr, 1.5);
  footprint(cr, main, sim.robot().pose_map(), sim.robot_config());
  cairo_stroke(cr);
  for (const Intervention& iv : sim.interventions()) {
    set_rgb(cr, 0xD000D0);
    const double x = main.px(iv.start_true_map.position()),
                 y = main.py(iv.start_true_map.position());
    cairo_move_to(cr, x, y - 9);
    cairo_line_to(cr, x + 8, y + 6);
    cairo_line_to(cr, x - 8, y + 6);
    cairo_close_path(cr);
    cairo_fill(cr);
    text(cr, x + 10, y, "LoRa", 12, 0xA000A0);
  }
  for (int k = 0; k < l.insets; ++k) {
    const ObstacleSnapshot& s = sim.snapshots()[static_cast<std::size_t>(k)];
    const double x = main.px(s.true_map.position()), y = main.py(s.true_map.position());
    set_rgb(cr, 0xFFFFFF, 0.8);
    cairo_arc(cr, x + 12, y - 12, 9, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
    text(cr, x + 8, y - 8, std::to_string(k + 1), 12, 0x000000);
  }
  cairo_restore(cr);
  set_rgb(cr, 0x000000);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, main.x0_px, main.y0_px - main.h_px, main.w_px, main.h_px);
  cairo_stroke(cr);
  char scale_label[64];
  std::snprintf(scale_label, sizeof scale_label, "5 m");
  cairo_move_to(cr, main.x0_px, main.y0_px + 14);
  cairo_line_to(cr, main.x0_px + 5.0 * main.scale, main.y0_px + 14);
  cairo_set_line_width(cr, 3.0);
  cairo_stroke(cr);
  text(cr, main.x0_px + 5.0 * main.scale + 6, main.y0_px + 18, scale_label, 12);
  // Insets.
  const double inset_top = main.y0_px + kMarginPx;
  for (int k = 0; k < l.insets; ++k) {
    const int row = k / l.insets_per_row, col = k % l.insets_per_row;
    draw_inset(cr, sim, img, sim.snapshots()[static_cast<std::size_t>(k)],
               kMarginPx + col * (kInsetPx + 20.0), inset_top + row * (kInsetPx + 40.0), k + 1);
  }
  cairo_surface_destroy(img);
}

}  // namespace

void write_exploration_figure(const Simulation& sim, const std::string& svg_path,
                              const std::string& png_path) {
  const Layout l = make_layout(sim);
  {
    cairo_surface_t* svg = cairo_svg_surface_create(svg_path.c_str(), l.width_px, l.height_px);
    if (cairo_surface_status(svg) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(svg);
      throw std::runtime_error(svg_path + ": cannot write the SVG");
    }
    cairo_t* cr = cairo_create(svg);
    draw(cr, sim, l);
    cairo_destroy(cr);
    cairo_surface_finish(svg);
    const cairo_status_t status = cairo_surface_status(svg);
    cairo_surface_destroy(svg);
    if (status != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error(svg_path + ": cannot write the SVG");
  }
  cairo_surface_t* png = cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, static_cast<int>(l.width_px), static_cast<int>(l.height_px));
  cairo_t* cr = cairo_create(png);
  draw(cr, sim, l);
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(png, png_path.c_str());
  cairo_surface_destroy(png);
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(png_path + ": cannot write the PNG");
}

}  // namespace rb5::sim
