// `rb5 robot --ros`: the robot program's sensor and pose seams fed from a ROS 1 graph (the
// RealSense driver's depth stream and RTAB-Map's tf, docs/ros.md), through the same ROS sources
// as rb5_ros_node (src/ros/ros_inputs.hpp), and its outputs on the graph through the same
// publishers (src/ros/ros_outputs.hpp: the grid, markers, coverage stack, state, events,
// diagnostics, the take-over services); the wheel command goes to the Teensy (~output
// motor_link, the default here) or to /cmd_vel (~output cmd_vel). The LoRa link stays in the
// program, as with --replay. The header has no ROS types: the program includes it
// only when built with ROS (RB5_WITH_ROS); the implementation is the library rb5::robot_ros,
// built where ROS is found (src/ros/CMakeLists.txt).
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "config/config.hpp"
#include "robot/event_log.hpp"
#include "robot/motor_output.hpp"
#include "robot/robot_runtime.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::robot {

class RosRobotIo {
 public:
  /// ros::init as node "rb5_robot" (the master from ROS_MASTER_URI, the namespace from
  /// ROS_NAMESPACE), reads rb5_ros_node's private parameters (~output defaults to motor_link:
  /// `motor_device`, the robot YAML's Teensy, which the program drives itself), advertises the
  /// outputs, waits for ROS time, the camera's first message and its mount in tf, and writes the
  /// camera's intrinsics, depth unit and mount into `core`. Throws std::runtime_error (or
  /// std::invalid_argument for a bad parameter) naming the problem, or when `stop` comes first.
  RosRobotIo(Config& core, const std::string& motor_device, const std::function<bool()>& stop);
  ~RosRobotIo();
  RosRobotIo(const RosRobotIo&) = delete;
  RosRobotIo& operator=(const RosRobotIo&) = delete;

  SensorSource& sensor();
  PoseSource& pose();
  /// ROS time (the wall clock, or /clock under use_sim_time): the runtime's clock [s].
  double now_s() const;
  /// False once ROS is shutting down (the master asked, or ros::shutdown()).
  bool ok() const;
  /// ~output cmd_vel: the wheel command as a Twist on ~cmd_vel_topic, for the runtime instead
  /// of the Teensy; nullptr with motor_link.
  MotorOutput* cmd_vel_output();
  /// Once the runtime exists: the ROS take-over services and teleop topics become its local
  /// teleop source, `log` (which must keep recent events) goes out on rb5/events, `motors` is
  /// the output /diagnostics reports on.
  void attach(RobotRuntime& runtime, EventLog& log, const MotorOutput& motors);
  /// Before each RobotRuntime::step(now_s): the ROS callbacks, then the frame handover.
  void before_step(double now_s, const RobotRuntime& runtime, double planning_period_s);
  /// After each step: the outputs (a new plan, the grid, state and diagnostics when due, events).
  void after_step(double now_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rb5::robot
