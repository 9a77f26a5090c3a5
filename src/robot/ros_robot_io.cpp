#include "robot/ros_robot_io.hpp"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <cmath>
#include <optional>
#include <string>

#include "ros/node_params.hpp"
#include "ros/ros_inputs.hpp"
#include "ros/ros_outputs.hpp"

namespace rb5::robot {

struct RosRobotIo::Impl {
  std::optional<ros::NodeHandle> nh, pnh;
  std::optional<ros1::RosOutputs> outputs;
  std::optional<ros1::RosInputs> inputs;
};

RosRobotIo::RosRobotIo(Config& core, const std::string& motor_device,
                       const std::function<bool()>& stop)
    : impl_(std::make_unique<Impl>()) {
  // No remappings from a command line: rb5 robot's own options are not ROS's.
  ros::init(ros::M_string{}, "rb5_robot", ros::init_options::NoSigintHandler);
  impl_->nh.emplace();
  impl_->pnh.emplace("~");
  ros1::NodeParams defaults;
  defaults.output = "motor_link";  // the robot YAML's Teensy, driven by the program itself
  defaults.serial_device = motor_device;
  const ros1::NodeParams params = ros1::read_node_params(*impl_->pnh, defaults);
  impl_->outputs.emplace(*impl_->nh, params, core.robot);
  if (!ros1::wait_for_ros_time(stop)) throw std::runtime_error("stopped before ROS time was valid");
  impl_->inputs.emplace(*impl_->nh, params, core, stop);
  ROS_INFO("rb5 robot: ROS sources up (camera frame '%s')", impl_->inputs->camera_frame().c_str());
}

RosRobotIo::~RosRobotIo() {
  impl_->inputs.reset();
  impl_->outputs.reset();
  impl_->pnh.reset();
  impl_->nh.reset();
  ros::shutdown();
}

SensorSource& RosRobotIo::sensor() {
  return impl_->inputs->sensor();
}
PoseSource& RosRobotIo::pose() {
  return impl_->inputs->pose();
}
double RosRobotIo::now_s() const {
  return ros::Time::now().toSec();
}
bool RosRobotIo::ok() const {
  return ros::ok();
}

MotorOutput* RosRobotIo::cmd_vel_output() {
  return impl_->outputs->cmd_vel_output();
}

void RosRobotIo::attach(RobotRuntime& runtime, EventLog& log, const MotorOutput& motors) {
  impl_->outputs->attach(*impl_->nh, *impl_->pnh, runtime, log, motors);
}

void RosRobotIo::after_step(double now_s) {
  // The planning step's own cost is not the step's here (the planning thread runs it).
  impl_->outputs->after_step(now_s, std::nan(""), *impl_->inputs);
}

void RosRobotIo::before_step(double now_s, const RobotRuntime& runtime, double planning_period_s) {
  ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0));
  impl_->inputs->before_step(now_s, runtime, planning_period_s);
}

}  // namespace rb5::robot
