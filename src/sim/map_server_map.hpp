// ROS map_server maps: a YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
// mode) and a PGM (P5/P2) or PNG image, turned into the occupancy values that ROS 1 map_server
// publishes (nav_msgs/OccupancyGrid data: -1 unknown, 0 free .. 100 occupied) with exactly its
// rules (map_server/src/image_loader.cpp, ROS Noetic):
//  - per pixel, the mean over the channels (in trinary mode or without alpha: all channels,
//    alpha included; otherwise the colour channels only);
//  - negate: mean = 255 - mean;
//  - raw: value = mean (truncated to int8, so values above 127 wrap negative as in ROS);
//  - otherwise occ = (255 - mean) / 255; occ > occupied_thresh -> 100; occ < free_thresh -> 0;
//    trinary, or a pixel with alpha 0 -> -1; scale -> 1 + 98 (occ - free) / (occ_th - free);
//  - image row 0 is the top; map row 0 (the origin) is the image's bottom row.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry.hpp"

namespace rb5::sim {

enum class MapMode { kTrinary, kScale, kRaw };

/// The map_server YAML's fields.
struct MapServerMetadata {
  std::string image_path;      ///< resolved against the YAML's folder
  double resolution_m = 0.05;  ///< metres per pixel
  Pose2 origin_map;            ///< pose of the lower-left pixel's corner (yaw must be 0)
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

/// An image as 8-bit channels, row 0 at the top (as stored in the file).
struct MapImage {
  int width = 0;
  int height = 0;
  int channels = 1;  ///< 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  bool has_alpha = false;
  std::vector<std::uint8_t> pixels;  ///< row-major, interleaved channels
};

/// Occupancy values in map order (row 0 at the bottom, as nav_msgs/OccupancyGrid).
struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  Vec2 origin_map = Vec2::Zero();
  std::vector<std::int8_t> data;
};

/// Reads a map_server YAML; throws WorldError naming the file and the problem.
MapServerMetadata read_map_server_yaml(const std::string& yaml_path);
/// Reads a PGM (P5 or P2, maxval up to 65535, scaled to 0..255) or PNG (any colour type, via
/// libpng, expanded to 8 bits); throws WorldError naming the file.
MapImage read_map_image(const std::string& image_path);
/// Applies map_server's rules to an image (pure function, no files).
OccupancyGrid occupancy_from_image(const MapImage& image, const MapServerMetadata& meta);

}  // namespace rb5::sim
