// ROS map_server maps: a YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
// mode) and an image (map_image.hpp), turned into the occupancy values that ROS 1 map_server
// publishes (nav_msgs/OccupancyGrid data: -1 unknown, 0 free .. 100 occupied) with exactly its
// rules (map_server/src/image_loader.cpp, ROS Noetic):
//  - per pixel, the mean over the channels (in trinary mode or without alpha: all channels,
//    alpha included; otherwise the colour channels only);
//  - negate: mean = 255 - mean;
//  - raw: value = mean (truncated to int8, so values above 127 wrap negative as in ROS);
//  - otherwise occ = (255 - mean) / 255; occ > occupied_thresh -> 100; occ < free_thresh -> 0;
//    trinary, or a pixel with alpha 0 -> -1; scale -> 1 + 98 (occ - free) / (occ_th - free);
//  - image row 0 is the top; map row 0 (the origin) is the image's bottom row;
//  - the origin's yaw rotates the grid about the origin (as rviz and nav2's consumers place it).
// Unknown YAML keys are ignored with a warning, as both map_server and nav2_map_server ignore them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "sim/map_image.hpp"

namespace rb5::sim {

enum class MapMode { kTrinary, kScale, kRaw };

/// The map_server YAML's fields.
struct MapServerMetadata {
  std::string image_path;      ///< resolved against the YAML's folder
  double resolution_m = 0.05;  ///< metres per pixel
  Pose2 origin_map;            ///< pose of the lower-left pixel's corner (any yaw)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
  std::vector<std::string> warnings;  ///< e.g. unknown keys (ignored, as the peers do)
};

/// Occupancy values in map order (row 0 at the bottom, as nav_msgs/OccupancyGrid).
struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  Vec2 origin_map = Vec2::Zero();  ///< the lower-left corner of cell (0, 0) [m, map]
  double origin_yaw_rad = 0.0;     ///< the grid's rotation about origin_map
  std::vector<std::int8_t> data;
};

/// Reads a map_server YAML; throws WorldError naming the file and the problem.
MapServerMetadata read_map_server_yaml(const std::string& yaml_path);
/// Applies map_server's rules to an image (pure function, no files). The data stay in the image's
/// order (as map_server publishes them); the origin keeps its yaw.
OccupancyGrid occupancy_from_image(const MapImage& image, const MapServerMetadata& meta);
/// The same map on an axis-aligned grid of the same resolution (yaw 0): each new cell takes the
/// value of the rotated cell under its centre, -1 (unknown) where none is. Exact for multiples of
/// 90 degrees; a copy when the yaw is 0.
OccupancyGrid axis_aligned(const OccupancyGrid& grid);

}  // namespace rb5::sim
