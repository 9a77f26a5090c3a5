// The run's picture in the style of the paper's Figs. 5-6, drawn once with cairo onto an SVG and
// a PNG surface: the map (walls dark, obstacles the robot drives over light brown, unknown grey),
// the explored region (seen reachable free space, light blue), the true trajectory (red) with the
// SLAM estimate beside it (dashed blue), the start, the interventions (magenta) and, below, one
// inset per named obstacle at its first detection: the vertices of the scan (obstacle extremes,
// nearest points and the field-of-view limits V_t, as empty circles), the chosen phi (cyan) and
// the guiding vector field of Eq. 4 (arrows).
#pragma once

#include <string>

namespace rb5::sim {

class Simulation;

/// Throws std::runtime_error naming the file when it cannot be written.
void write_exploration_figure(const Simulation& sim, const std::string& svg_path,
                              const std::string& png_path);

}  // namespace rb5::sim
