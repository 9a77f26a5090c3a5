#include "ros/node_params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ros/param_range.hpp"

namespace rb5::ros1 {
namespace {

// A list of numbers from a YAML list parameter (launch files, rosparam) or from a string such as
// "[0, 0, 26.2, 0, ...]" (roscpp passes `_boundary:=[...]` on the command line as a string).
std::vector<double> read_number_list(const ros::NodeHandle& nh, const std::string& name) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return {};
  std::vector<double> out;
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("rb5 ROS node: ~" + name + ": " + why);
  };
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    std::string text = static_cast<std::string>(value);
    for (char& c : text) {
      if (c == '[' || c == ']' || c == ',') c = ' ';
    }
    std::istringstream in(text);
    double v = 0.0;
    while (in >> v) out.push_back(v);
    if (!in.eof()) throw bad("'" + static_cast<std::string>(value) + "' is not a list of numbers");
    return out;
  }
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) throw bad("not a list of numbers");
  for (int i = 0; i < value.size(); ++i) {
    XmlRpc::XmlRpcValue& v = value[i];
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      out.push_back(static_cast<double>(v));
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      out.push_back(static_cast<int>(v));
    } else {
      throw bad("element " + std::to_string(i) + " is not a number");
    }
  }
  return out;
}

}  // namespace

NodeParams read_node_params(const ros::NodeHandle& nh, NodeParams defaults) {
  NodeParams p = std::move(defaults);
  nh.param("config", p.config_path, p.config_path);
  p.boundary_m = read_number_list(nh, "boundary");
  nh.param("depth_topic", p.depth_topic, p.depth_topic);
  nh.param("camera_info_topic", p.camera_info_topic, p.camera_info_topic);
  nh.param("cloud_topic", p.cloud_topic, p.cloud_topic);
  nh.param("camera_mount", p.camera_mount, p.camera_mount);
  nh.param("camera_mount_wait_s", p.camera_mount_wait_s, p.camera_mount_wait_s);
  nh.param("map_frame", p.sources.map_frame, p.sources.map_frame);
  nh.param("odom_frame", p.sources.odom_frame, p.sources.odom_frame);
  nh.param("base_frame", p.sources.base_frame, p.sources.base_frame);
  nh.param("frame_age_limit_s", p.sources.frame_age_limit_s, p.sources.frame_age_limit_s);
  nh.param("tf_wait_s", p.sources.tf_wait_s, p.sources.tf_wait_s);
  nh.param("depth_unit_m", p.sources.depth_unit_m, p.sources.depth_unit_m);
  nh.param("loop_closure_jump_m", p.sources.jump.jump_m, p.sources.jump.jump_m);
  nh.param("loop_closure_jump_rad", p.sources.jump.jump_rad, p.sources.jump.jump_rad);
  nh.param("rtabmap_info_topic", p.rtabmap_info_topic, p.rtabmap_info_topic);
  nh.param("closure_merge_s", p.sources.closure_merge_s, p.sources.closure_merge_s);
  nh.param("output", p.output, p.output);
  nh.param("cmd_vel_topic", p.cmd_vel_topic, p.cmd_vel_topic);
  nh.param("serial_device", p.serial_device, p.serial_device);
  nh.param("serial_baud", p.serial_baud, p.serial_baud);
  nh.param("control_rate_hz", p.control_rate_hz, p.control_rate_hz);
  nh.param("grid_period_s", p.grid_period_s, p.grid_period_s);
  nh.param("diagnostics_period_s", p.diagnostics_period_s, p.diagnostics_period_s);
  nh.param("state_period_s", p.state_period_s, p.state_period_s);
  nh.param("teleop_command_lifetime_s", p.teleop_command_lifetime_s, p.teleop_command_lifetime_s);
  nh.param("teleop_quiet_timeout_s", p.teleop_quiet_timeout_s, p.teleop_quiet_timeout_s);
  nh.param("min_planning_interval_s", p.min_planning_interval_s, p.min_planning_interval_s);
  nh.param("lock_step", p.lock_step, p.lock_step);
  validate(p);
  return p;
}

void validate(const NodeParams& p) {
  validate(p.sources);
  if (p.camera_mount != "auto" && p.camera_mount != "tf" && p.camera_mount != "config") {
    throw std::invalid_argument("rb5 ROS node: ~camera_mount = '" + p.camera_mount +
                                "' is not auto, tf or config");
  }
  if (p.output != "cmd_vel" && p.output != "motor_link") {
    throw std::invalid_argument("rb5 ROS node: ~output = '" + p.output +
                                "' is not cmd_vel or motor_link");
  }
  if (p.output == "motor_link" && p.serial_device.empty()) {
    throw std::invalid_argument("rb5 ROS node: ~output = motor_link needs ~serial_device");
  }
  if (p.cloud_topic.empty() && (p.depth_topic.empty() || p.camera_info_topic.empty())) {
    throw std::invalid_argument(
        "rb5 ROS node: give ~depth_topic and ~camera_info_topic, or ~cloud_topic");
  }
  if (!p.boundary_m.empty() && (p.boundary_m.size() < 6 || p.boundary_m.size() % 2 != 0)) {
    throw std::invalid_argument("rb5 ROS node: ~boundary has " +
                                std::to_string(p.boundary_m.size()) +
                                " numbers; give x1, y1, x2, y2, ... for at least 3 points");
  }
  for (double v : p.boundary_m) {
    if (!std::isfinite(v)) throw std::invalid_argument("rb5 ROS node: ~boundary is not finite");
  }
  check_param_range("rb5 ROS node", "camera_mount_wait_s", p.camera_mount_wait_s, 0.0, 60.0);
  check_param_range("rb5 ROS node", "serial_baud", p.serial_baud, 9600, 4000000);
  check_param_range("rb5 ROS node", "control_rate_hz", p.control_rate_hz, 2.0, 200.0);
  check_param_range("rb5 ROS node", "grid_period_s", p.grid_period_s, 0.1, 60.0);
  check_param_range("rb5 ROS node", "diagnostics_period_s", p.diagnostics_period_s, 0.1, 60.0);
  check_param_range("rb5 ROS node", "state_period_s", p.state_period_s, 0.1, 60.0);
  check_param_range("rb5 ROS node", "teleop_command_lifetime_s", p.teleop_command_lifetime_s, 0.05,
                    5.0);
  check_param_range("rb5 ROS node", "teleop_quiet_timeout_s", p.teleop_quiet_timeout_s, 0.5, 60.0);
  if (p.min_planning_interval_s != 0.0) {
    check_param_range("rb5 ROS node", "min_planning_interval_s", p.min_planning_interval_s, 0.01,
                      60.0);
  }
}

}  // namespace rb5::ros1
