// The robot runtime's inputs from a ROS graph, shared by rb5_ros_node and `rb5 robot --ros`: the
// camera's first message (its intrinsics and frame), the camera mount from tf, the sensor and
// pose sources (ros_sources.hpp) with their subscriptions, and the frame handover before each
// runtime step. Callbacks run on the caller's thread (the global callback queue).
#pragma once
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "robot/robot_runtime.hpp"
#include "ros/node_diagnostics.hpp"
#include "ros/node_params.hpp"
#include "ros/problem_log.hpp"
#include "ros/ros_sources.hpp"

namespace rb5::ros1 {

/// Waits until ROS time is valid (under use_sim_time: the first /clock); false when `stop` (or
/// ROS shutting down) comes first.
bool wait_for_ros_time(const std::function<bool()>& stop);

class RosInputs {
 public:
  /// Waits for the camera's first message (camera_info, or the first cloud with
  /// NodeParams::cloud_topic) and its mount in tf (NodeParams::camera_mount), then writes the
  /// camera's intrinsics, depth unit and mount into `core` and subscribes. Throws
  /// std::runtime_error naming the problem, or when `stop` comes first.
  RosInputs(ros::NodeHandle& nh, const NodeParams& params, Config& core,
            const std::function<bool()>& stop);

  robot::SensorSource& sensor() { return *sensor_; }
  robot::PoseSource& pose() { return *pose_; }
  /// Before each RobotRuntime::step(now_s): a frame is handed over only when the runtime will
  /// plan on it in this step (its `planning_period_s` has passed since it last planned), so that
  /// it is planned with the pose at its own stamp: a rosbag replay of the same messages decides
  /// the same way.
  void before_step(double now_s, const robot::RobotRuntime& runtime, double planning_period_s);

  const SourceCounters& counters() const { return sensor_->counters(); }
  const ProblemLog& problems() const { return problems_; }
  /// Conversion (in the callbacks) and tf look-up (in before_step) costs [ms, wall].
  NodeTimings& timings() { return timings_; }
  double last_stamp_s() const { return sensor_->last_stamp_s(); }
  const std::string& camera_frame() const { return camera_frame_; }
  /// The stamp of the newest map -> base_link in tf (-inf when there is none) [s].
  double latest_pose_stamp_s() const;

 private:
  tf2_ros::Buffer tf_{ros::Duration(30.0)};
  tf2_ros::TransformListener listener_{tf_};
  ProblemLog problems_;
  std::string camera_frame_;
  std::optional<RosSensorSource> sensor_;
  std::optional<RosPoseSource> pose_;
  std::vector<ros::Subscriber> subs_;
  NodeTimings timings_;
  std::size_t planned_ = 0;
  double last_step_s_ = -1e300;
  double last_plan_s_ = -1e300;
};

}  // namespace rb5::ros1
