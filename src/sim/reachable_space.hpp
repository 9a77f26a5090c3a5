// The ground truth of "what there is to explore": the free space reachable by the robot's
// footprint from the start. Centre positions where the footprint's width fits (fitting_centres():
// no blocking cell centre nearer than half the width plus half a cell, as the body's collision
// check counts cells; the robot then fits lengthwise in any passage at least as wide as it is)
// are flood-filled
// (8-connected) from the start; the reachable free space is every non-blocking cell within half
// the width of a reachable centre (the reachable centres dilated by the footprint), inside the
// world's boundary V when it has one, and that the camera can see from somewhere reachable: a
// cell counts only when a reachable centre lies between view.near_m and view.far_m from it with
// no blocking cell between (the camera sees the floor only beyond its near blind zone, up to the
// perception range; a strip that is only ever within the blind zone, e.g. the last decimetres of
// a dead end the footprint cannot enter, is not counted against the explorer).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "sim/collision_map.hpp"

namespace rb5::sim {

/// What the camera can see from a robot centre: floor cells between near_m and far_m from it
/// (measured from the centre; the camera looks along the heading). far_m <= 0: no visibility
/// condition (every reachable free cell counts).
struct ViewLimits {
  double near_m = 0.0;
  double far_m = 0.0;
};

struct ReachableSpace {
  std::vector<std::uint8_t> fits;    ///< per cell: 1 = the footprint's width fits there
  std::vector<std::uint8_t> centre;  ///< per cell: 1 = a reachable centre position
  std::vector<std::uint8_t> free;    ///< per cell: 1 = reachable free space (the coverage truth)
  std::size_t centre_cells = 0;
  std::size_t free_cells = 0;
  std::size_t blind_cells = 0;  ///< reachable free cells left out: never visible from a centre
};

/// With a boundary polygon (the world's V; empty = none), only cells whose centres are inside it
/// count.
ReachableSpace compute_reachable_space(const CollisionMap& collision, const Vec2& start_map,
                                       const std::vector<Vec2>& boundary_map = {},
                                       const ViewLimits& view = {});

/// Per cell: 1 where the footprint's width fits, at the cell's centre or at a point of its edge or
/// corner: no blocking cell's centre nearer than CollisionMap::fit_clearance_m() (the body counts
/// a cell as its square, so a nearer point collides at every heading). Sampling the cell's edge
/// too keeps a doorway of an even number of cells, which the body passes between two centres.
std::vector<std::uint8_t> fitting_centres(const CollisionMap& collision);

/// The fitting_centres() cells, labelled by 8-connected component (0 =
/// not a centre).
std::vector<int> label_centre_components(const CollisionMap& collision, int& component_count);

}  // namespace rb5::sim
