// What the explorer knows, as ROS messages for RViz, rosbag and other nodes: the explored grid
// (nav_msgs/OccupancyGrid), the chosen path function, the candidate set and the obstacle
// vertices (visualization_msgs/MarkerArray), the coverage stack (nav_msgs/Path) and a one-line
// text of the chosen phi that two runs can be compared by. Plain functions of the explorer's
// read-only state; the node decides when to publish.
#pragma once
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "explorer/explorer.hpp"
#include "path/path_sampling.hpp"

namespace rb5::ros1 {

/// The touched part of the grid (ROS convention: 0 free, 100 occupied, -1 unknown), in `frame_id`.
nav_msgs::OccupancyGrid occupancy_grid(const ExploredGrid& grid, const std::string& frame_id,
                                       const ros::Time& stamp);

/// Namespaces "phi" (the chosen path function's zero level set, sampled), "candidates" (green
/// feasible, red infeasible, the chosen one thicker) and "obstacle_vertices" (last scan's
/// obstacle extremes and nearest points, in map). Markers of the previous call are replaced.
visualization_msgs::MarkerArray plan_markers(const Explorer& explorer, const std::string& frame_id,
                                             const ros::Time& stamp);

/// One pose per coverage-stack entry (where each phi was chosen), oldest first.
nav_msgs::Path coverage_stack_path(const std::vector<CoverageEntry>& stack,
                                   const std::string& frame_id, const ros::Time& stamp);

/// "line x y heading" / "circle cx cy r" / "cubic x y yaw a b c d x_end", %.6g each.
std::string describe(const PathFunction& phi);

/// Points on phi's zero level set (map frame), for drawing (shared with the base station).
using rb5::sample_path;

}  // namespace rb5::ros1
