// A simulated world: the height grid plus what the run needs to know about it (start pose,
// exploration boundary V, named obstacles for the pictures, an optional goal). Frame: `map`.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "sim/height_grid.hpp"

namespace rb5::sim {

/// A bad world or map file: the message names the file and what is wrong.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A named obstacle (a door, a wheel) whose first detection gets an inset in the picture.
struct NamedObstacle {
  std::string name;
  std::vector<Vec2> outline_map;  ///< closed polygon on the ground [m, map]
  double height_m = 0.0;
};

/// Reaching this disc ends an open-circuit run (the tunnel's far end).
struct GoalRegion {
  Vec2 centre_map = Vec2::Zero();
  double radius_m = 1.0;
};

struct World {
  std::string name;
  std::string source_path;  ///< the YAML it was loaded from
  HeightGrid grid;
  Pose2 start_map;                 ///< where the robot starts (true pose)
  std::vector<Vec2> boundary_map;  ///< exploration boundary V (polygon); empty = none
  std::vector<NamedObstacle> obstacles;
  std::optional<GoalRegion> goal;
  /// The geometric tests (a cell against a shape, a grid row against an edge) the loader made
  /// rasterising the shapes: its work, bounded by the shapes' own areas (0 for map_server maps).
  std::size_t rasterise_tests = 0;
  std::vector<std::string> warnings;  ///< what the loader accepted but the user should know
};

}  // namespace rb5::sim
