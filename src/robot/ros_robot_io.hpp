// `rb5 robot --ros`: the robot program's sensor and pose seams fed from a ROS 1 graph (the
// RealSense driver's depth stream and RTAB-Map's tf, docs/ros.md), through the same ROS sources
// as rb5_ros_node (src/ros/ros_inputs.hpp); the wheel command goes to the Teensy and the LoRa
// link stays in the program, as with --replay. The header has no ROS types: the program includes it
// only when built with ROS (RB5_WITH_ROS); the implementation is the library rb5::robot_ros,
// built where ROS is found (src/ros/CMakeLists.txt).
#pragma once
#include <functional>
#include <memory>

#include "config/config.hpp"
#include "robot/robot_runtime.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::robot {

class RosRobotIo {
 public:
  /// ros::init as node "rb5_robot" (the master from ROS_MASTER_URI), reads the ROS side's
  /// private parameters (rb5_ros_node's inputs: topics, frames, frame age, camera mount),
  /// waits for ROS time, the camera's first message and its mount in tf, and writes the camera's
  /// intrinsics, depth unit and mount into `core`. Throws std::runtime_error (or
  /// std::invalid_argument for a bad parameter) naming the problem, or when `stop` comes first.
  RosRobotIo(Config& core, const std::function<bool()>& stop);
  ~RosRobotIo();
  RosRobotIo(const RosRobotIo&) = delete;
  RosRobotIo& operator=(const RosRobotIo&) = delete;

  SensorSource& sensor();
  PoseSource& pose();
  /// ROS time (the wall clock, or /clock under use_sim_time): the runtime's clock [s].
  double now_s() const;
  /// False once ROS is shutting down (the master asked, or ros::shutdown()).
  bool ok() const;
  /// Before each RobotRuntime::step(now_s): the ROS callbacks, then the frame handover.
  void before_step(double now_s, const RobotRuntime& runtime, double planning_period_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rb5::robot
