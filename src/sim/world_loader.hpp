// Loads a world from a YAML file: either a ROS map_server map (a YAML with an `image` key) or an
// rb5 world (walls and obstacles as shapes with heights; see docs/simulator.md). This is the
// simulator's file adapter: errors are WorldError naming the file and the problem.
#pragma once

#include <string>
#include <vector>

#include "common/robot_config.hpp"
#include "sim/map_server_map.hpp"
#include "sim/world.hpp"

namespace rb5::sim {

struct WorldLoadOptions {
  RobotConfig robot;                ///< footprint for the start-pose check and the automatic start
  double map_wall_height_m = 2.5;   ///< height of occupied map_server cells [m], finite > 0
  bool map_unknown_is_wall = true;  ///< map_server "unknown" (-1) cells become walls too
  /// map_server maps: the building's boundary (map frame; empty = none): outside it is unknown,
  /// and it is the world's boundary V (map_outside.hpp).
  std::vector<Vec2> map_boundary_map;
  /// map_server maps: free space connected to the image border is outside (unknown).
  bool map_outside_from_border = false;
  double map_outside_gap_m = 3.0;  ///< gaps in the outer wall narrower than this hold [m], > 0
};

World load_world(const std::string& yaml_path, const WorldLoadOptions& options = {});

/// Throws WorldError (naming the world's file) when the start pose is outside the world or the
/// footprint there overlaps a wall or obstacle.
void check_start_pose(const World& world, const RobotConfig& robot);

/// map_server occupancy -> heights: value > 50 is a wall, 0..50 floor, negative unknown.
World world_from_occupancy(const OccupancyGrid& occupancy, const WorldLoadOptions& options,
                           const std::string& name, const std::string& source_path);

/// The automatic start's heading looks for open floor up to this far ahead [m] (the camera's
/// 3 m perception range: beyond it a longer run shows the robot nothing more at the start).
inline constexpr double kStartViewM = 3.0;

/// Picks a start for a map without one: in the largest region the footprint can reach, the cell
/// nearest the region's centroid with room to turn, facing the heading (of 16) the footprint can
/// drive farthest along, up to kStartViewM. Throws WorldError when the footprint fits nowhere.
Pose2 automatic_start(const World& world, const RobotConfig& robot);

}  // namespace rb5::sim
