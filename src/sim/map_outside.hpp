// The outside of a building in a map_server map. Some maps mark it free (willow_garage_full):
// then the robot "explores" the car park and coverage counts it. Two ways to say what the
// building is, both turning the outside into unknown space (a wall to the simulator):
//  - a boundary polygon in the map frame (on the command line or in a side file);
//  - automatically: free space connected to the image border is outside. The flood from the
//    border passes only where a disc of `gap_m` fits between occupied cells, so gaps in a
//    scanned outer wall narrower than that (sparse laser returns, doors) hold; a wider gap
//    leaks into the building: give a polygon then.
#pragma once

#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "sim/map_server_map.hpp"

namespace rb5::sim {

/// Cells whose centres are outside the polygon (map frame, >= 3 vertices) become -1 (unknown).
/// Returns how many cells changed.
std::size_t mask_outside_polygon(OccupancyGrid& grid, const std::vector<Vec2>& boundary_map);

/// Free cells (0..50) reached from the grid's border (4-connected, through cells at least gap_m / 2
/// from every occupied cell, then grown by gap_m / 2) become -1 (unknown). Returns how many cells
/// changed.
std::size_t mask_outside_from_border(OccupancyGrid& grid, double gap_m = 3.0);

/// Reads a boundary side file: a YAML with `boundary: [[x, y], ...]` (metres, map frame, at least
/// 3 points). Throws WorldError naming the file and the problem.
std::vector<Vec2> read_boundary_file(const std::string& path);

/// "x1,y1,x2,y2,..." -> points; throws WorldError unless there are >= 3 finite pairs.
std::vector<Vec2> boundary_from_numbers(const std::vector<double>& xy);

}  // namespace rb5::sim
