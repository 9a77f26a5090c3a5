#include "bench/coverage_plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace rb5::bench {

namespace {

constexpr double kWidthPx = 640.0;
constexpr double kHeightPx = 400.0;
constexpr double kLeftPx = 60.0, kRightPx = 20.0, kTopPx = 36.0, kBottomPx = 46.0;

unsigned planner_colour(const std::string& planner) {
  if (planner == "rb5") return 0xd62728;
  if (planner == "frontier") return 0x1f77b4;
  if (planner == "gap") return 0x2ca02c;
  return 0x555555;
}

void set_rgb(cairo_t* cr, unsigned hex, double alpha = 1.0) {
  cairo_set_source_rgba(cr, ((hex >> 16) & 255) / 255.0, ((hex >> 8) & 255) / 255.0,
                        (hex & 255) / 255.0, alpha);
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

// A round axis step giving about five ticks over [0, span].
double tick_step(double span) {
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

void write_coverage_plot(const std::vector<PlotLine>& lines, const std::string& title,
                         const std::string& x_label, const std::string& png_path) {
  double x_max = 1.0;
  for (const PlotLine& l : lines) {
    for (double x : l.x) {
      if (std::isfinite(x)) x_max = std::max(x_max, x);
    }
  }
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(kWidthPx),
                                 static_cast<int>(kHeightPx)),
      &cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> ctx(cairo_create(surface.get()),
                                                         &cairo_destroy);
  cairo_t* cr = ctx.get();
  set_rgb(cr, 0xffffff);
  cairo_paint(cr);
  const double w = kWidthPx - kLeftPx - kRightPx, h = kHeightPx - kTopPx - kBottomPx;
  auto px = [&](double x) { return kLeftPx + w * x / x_max; };
  auto py = [&](double c) { return kTopPx + h * (1.0 - c); };

  // Grid and axes.
  cairo_set_line_width(cr, 1.0);
  set_rgb(cr, 0xdddddd);
  const double step = tick_step(x_max);
  for (double x = 0.0; x <= x_max + 1e-9; x += step) {
    cairo_move_to(cr, px(x), py(0.0));
    cairo_line_to(cr, px(x), py(1.0));
  }
  for (int k = 0; k <= 10; ++k) {
    cairo_move_to(cr, px(0.0), py(0.1 * k));
    cairo_line_to(cr, px(x_max), py(0.1 * k));
  }
  cairo_stroke(cr);
  set_rgb(cr, 0x000000);
  cairo_rectangle(cr, kLeftPx, kTopPx, w, h);
  cairo_stroke(cr);
  char buf[32];
  for (double x = 0.0; x <= x_max + 1e-9; x += step) {
    std::snprintf(buf, sizeof buf, "%g", x);
    text(cr, px(x) - 10.0, py(0.0) + 16.0, buf, 11.0);
  }
  for (int k = 0; k <= 10; k += 2) {
    std::snprintf(buf, sizeof buf, "%d %%", 10 * k);
    text(cr, 8.0, py(0.1 * k) + 4.0, buf, 11.0);
  }
  text(cr, kLeftPx + 0.5 * w - 40.0, kHeightPx - 10.0, x_label, 12.0);
  text(cr, kLeftPx, 22.0, title, 14.0);

  // The runs, then a legend of the planners present.
  cairo_set_line_width(cr, 1.6);
  std::vector<std::string> present;
  for (const PlotLine& l : lines) {
    if (std::find(present.begin(), present.end(), l.planner) == present.end()) {
      present.push_back(l.planner);
    }
    set_rgb(cr, planner_colour(l.planner), 0.8);
    bool started = false;
    for (std::size_t i = 0; i < l.x.size() && i < l.coverage.size(); ++i) {
      if (!std::isfinite(l.x[i]) || !std::isfinite(l.coverage[i])) continue;
      if (!started)
        cairo_move_to(cr, px(l.x[i]), py(l.coverage[i]));
      else
        cairo_line_to(cr, px(l.x[i]), py(l.coverage[i]));
      started = true;
    }
    cairo_stroke(cr);
  }
  double ly = kTopPx + h - 12.0 - 16.0 * static_cast<double>(present.size());
  for (const std::string& p : present) {
    ly += 16.0;
    set_rgb(cr, planner_colour(p));
    cairo_rectangle(cr, kLeftPx + w - 110.0, ly - 8.0, 18.0, 4.0);
    cairo_fill(cr);
    set_rgb(cr, 0x000000);
    text(cr, kLeftPx + w - 86.0, ly - 2.0, p, 12.0);
  }
  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), png_path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(png_path + ": cannot write the picture");
  }
}

}  // namespace rb5::bench
