// The bench's per-map pictures: coverage (0-100 %) over time or over distance, one line per run,
// coloured by planner (rb5 red, frontier blue, gap green), with a legend. Written as PNG by cairo.
#pragma once

#include <string>
#include <vector>

namespace rb5::bench {

struct PlotLine {
  std::string planner;
  std::vector<double> x;         ///< time [s] or distance [m]
  std::vector<double> coverage;  ///< 0..1, same length as x
};

/// Throws std::runtime_error naming the file when it cannot be written.
void write_coverage_plot(const std::vector<PlotLine>& lines, const std::string& title,
                         const std::string& x_label, const std::string& png_path);

}  // namespace rb5::bench
