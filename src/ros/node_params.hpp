// The rb5 node's ROS parameters (private namespace ~), their defaults (topic names as
// realsense2_camera and rtabmap_ros publish them) and their checks. docs/ros.md lists them.
#pragma once
#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "ros/ros_sources.hpp"

namespace rb5::ros1 {

struct NodeParams {
  std::string config_path;  ///< the core's YAML (docs/core.md); "" = the defaults
  /// The exploration boundary V in map, x1, y1, x2, y2, ... [m] (at least 3 points; empty =
  /// the config's explorer.boundary_map).
  std::vector<double> boundary_m;
  // Inputs.
  std::string depth_topic = "/camera/depth/image_rect_raw";
  std::string camera_info_topic = "/camera/depth/camera_info";
  std::string cloud_topic;  ///< non-empty: plan on PointCloud2 (e.g. /camera/depth/color/points)
  std::string rtabmap_info_topic = "/rtabmap/info";  ///< loop closures from it ("" = not read)
  /// "auto": the camera mount from tf (base_link -> the camera's frame) when published within
  /// camera_mount_wait_s, else the config's extrinsics; "tf": required from tf; "config".
  std::string camera_mount = "auto";
  double camera_mount_wait_s = 2.0;  ///< [s; 0 .. 60]
  RosSourceConfig sources;
  // Outputs.
  std::string output = "cmd_vel";  ///< cmd_vel | motor_link
  std::string cmd_vel_topic = "/cmd_vel";
  std::string serial_device;  ///< output motor_link: the Teensy's serial port
  int serial_baud = 115200;
  double control_rate_hz = 20.0;           ///< [Hz; 2 .. 200]
  double grid_period_s = 1.0;              ///< /rb5/explored every [s; 0.1 .. 60]
  double diagnostics_period_s = 1.0;       ///< /diagnostics every [s; 0.1 .. 60]
  double state_period_s = 1.0;             ///< rb5/state every (and after each plan) [s; 0.1 .. 60]
  double teleop_command_lifetime_s = 0.5;  ///< a teleop Twist expires after [s; 0.05 .. 5]
  /// Manual mode with no teleop Twist or service call for this long: hold [s; 0.5 .. 60].
  double teleop_quiet_timeout_s = 3.0;
  /// Planning at most this often [s; 0.01 .. 60; 0 = the config's explorer.planning_period_s].
  double min_planning_interval_s = 0.0;
  /// Lock-step with a simulator (rb5_sim_node ~lock_step): publish rb5/lock_step, what the node
  /// has taken in and put out, whenever it changes, so that the simulator holds its clock until
  /// the node has taken every input of a tick and stepped on it.
  bool lock_step = false;
};

/// Reads every parameter from `private_nh` (unset ones keep `defaults`: the values above for
/// rb5_ros_node); throws std::invalid_argument naming the parameter when a value is out of range
/// or unknown.
NodeParams read_node_params(const ros::NodeHandle& private_nh, NodeParams defaults = {});
void validate(const NodeParams& params);

}  // namespace rb5::ros1
