// The robot runtime's outputs on a ROS graph and its ROS-side teleop, shared by rb5_ros_node and
// `rb5 robot --ros`: the wheel command on /cmd_vel (or the caller's motor link), the explored
// grid, the plan as markers, the coverage stack, the chosen phi, the state, the event log and
// diagnostics; the take-over services and the teleop topics as the runtime's local teleop source
// (ros_teleop.hpp). Everything runs on the runtime's thread (the global callback queue).
#pragma once
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/robot_config.hpp"
#include "radio/teleop_state_machine.hpp"
#include "robot/event_log.hpp"
#include "robot/motor_output.hpp"
#include "robot/robot_runtime.hpp"
#include "ros/cmd_vel_output.hpp"
#include "ros/node_params.hpp"
#include "ros/ros_inputs.hpp"
#include "ros/ros_teleop.hpp"

namespace rb5::ros1 {

class RosOutputs {
 public:
  /// Advertises every output in `nh` (rb5/explored, rb5/plan_markers, rb5/coverage_stack,
  /// rb5/state, rb5/chosen_phi, rb5/events, /diagnostics, and ~cmd_vel_topic with ~output
  /// cmd_vel). Construct it before waiting for the camera: a subscriber (a recorder, RViz, a
  /// test's checker) then connects while rb5 sets up and misses none of the first decisions.
  RosOutputs(ros::NodeHandle& nh, const NodeParams& params, const RobotConfig& robot);

  /// ~output cmd_vel: the wheel command as a Twist on ~cmd_vel_topic; nullptr with motor_link
  /// (the caller drives the Teensy).
  robot::MotorOutput* cmd_vel_output() { return cmd_vel_ ? &*cmd_vel_ : nullptr; }

  /// The ROS teleop becomes the runtime's local teleop source, in autonomy: services ~take_over,
  /// ~hand_back, ~hold, ~estop, ~release_estop in `pnh`, topics rb5/teleop/cmd_vel (the person's
  /// Twist) and rb5/teleop/request (the same requests by name, so that a rosbag records them).
  /// Each request is an event in `log`, whose events go out on rb5/events (`log` must keep
  /// recent events); `motors` is the output /diagnostics reports on. Once, before the first step.
  void attach(ros::NodeHandle& nh, ros::NodeHandle& pnh, robot::RobotRuntime& runtime,
              robot::EventLog& log, const robot::MotorOutput& motors);

  /// After each RobotRuntime::step(now_s) (`step_ms`: its wall time): a new plan's markers,
  /// coverage stack, phi and state; the grid, state and diagnostics when due; new events; with
  /// ~lock_step, rb5/lock_step when it changed. What reads the explorer waits while the
  /// runtime's planning thread runs.
  void after_step(double now_s, double step_ms, RosInputs& inputs);

  radio::TeleopMode teleop_mode() const { return teleop_.output().mode; }

 private:
  void on_request(TeleopRequest request, std_srvs::Trigger::Response* res);
  void publish_plan(double now_s, const RosInputs& inputs);
  void publish_state(double now_s, const RosInputs& inputs);
  void publish_events();
  void publish_lock_step(double now_s, const RosInputs& inputs);

  NodeParams params_;
  RobotConfig robot_;
  ros::Publisher grid_, markers_, stack_, state_, phi_, events_, diag_, lock_step_;
  std::optional<CmdVelOutput> cmd_vel_;
  radio::TeleopStateMachine teleop_;
  robot::RobotRuntime* runtime_ = nullptr;
  robot::EventLog* log_ = nullptr;
  const robot::MotorOutput* motors_ = nullptr;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  std::size_t planned_ = 0;
  bool plan_unpublished_ = false;
  std::size_t events_published_ = 0;
  std::size_t teleop_in_ = 0;  ///< messages on rb5/teleop/cmd_vel and rb5/teleop/request
  std::string last_lock_step_;
  double next_grid_s_ = 0.0, next_diag_s_ = 0.0, next_state_s_ = 0.0;
};

}  // namespace rb5::ros1
