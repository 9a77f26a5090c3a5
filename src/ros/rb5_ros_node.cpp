// rb5_ros_node: the robot runtime (src/robot) on a ROS 1 graph. In: depth image + camera_info
// (or PointCloud2) from the RealSense driver, the pose from tf (RTAB-Map's map -> odom ->
// base_link). Out: /cmd_vel (or the Teensy over the motor link), the explored grid, the plan as
// markers, the coverage stack, the state, events and diagnostics. The teleop services and topic
// are the runtime's local teleop source (ros_teleop.hpp: the LoRa take-over's rules). One thread:
// callbacks, then one runtime step, then the publishers.
// Parameters, topics and frames: docs/ros.md.
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <memory>
#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "drive/motor_link.hpp"
#include "robot/robot_runtime.hpp"
#include "ros/node_params.hpp"
#include "ros/ros_inputs.hpp"
#include "ros/ros_outputs.hpp"

namespace rb5::ros1 {
namespace {

// SIGINT/SIGTERM: leave the loop with ROS still up, so that the stop reaches /cmd_vel (or the
// motor link) and the summary is logged before ros::shutdown().
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) {
  g_stop_signal = signal;
}

double wall_ms_since(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

class Rb5Node {
 public:
  Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params, const Config& core,
          RosInputs& inputs, RosOutputs& outputs);
  void run();

 private:
  NodeParams params_;
  Config core_;
  RosInputs& inputs_;
  RosOutputs& outputs_;
  std::unique_ptr<MotorLink> motor_link_;
  std::unique_ptr<robot::MotorOutput> motor_link_output_;
  robot::EventLog log_{nullptr, 1000};
  std::unique_ptr<robot::RobotRuntime> runtime_;
  double planning_period_s_ = 0.0;  ///< the runtime's RuntimeOptions::planning_period_s
};

Rb5Node::Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params,
                 const Config& core, RosInputs& inputs, RosOutputs& outputs)
    : params_(params), core_(core), inputs_(inputs), outputs_(outputs) {
  robot::MotorOutput* output = outputs_.cmd_vel_output();
  if (!output) {
    MotorLinkOptions options;
    options.serial.device = params_.serial_device;
    options.serial.baud = params_.serial_baud;
    motor_link_ = std::make_unique<MotorLink>(options);
    motor_link_output_ = std::make_unique<robot::MotorLinkOutput>(*motor_link_);
    output = motor_link_output_.get();
  }
  robot::RuntimeOptions options;
  options.control_period_s = 1.0 / params_.control_rate_hz;
  options.planning_period_s = params_.min_planning_interval_s > 0.0
                                  ? params_.min_planning_interval_s
                                  : core_.explorer.planning_period_s;
  planning_period_s_ = options.planning_period_s;
  runtime_ = std::make_unique<robot::RobotRuntime>(core_, inputs_.sensor(), inputs_.pose(), *output,
                                                   log_, options);
  outputs_.attach(nh, pnh, *runtime_, log_, *output);
}

void Rb5Node::run() {
  ros::CallbackQueue& queue = *ros::getGlobalCallbackQueue();
  double now_s = ros::Time::now().toSec();
  while (ros::ok() && !g_stop_signal) {
    queue.callAvailable(ros::WallDuration(0.002));
    now_s = ros::Time::now().toSec();
    inputs_.before_step(now_s, *runtime_, planning_period_s_);
    const auto t1 = std::chrono::steady_clock::now();
    runtime_->step(now_s);
    outputs_.after_step(now_s, wall_ms_since(t1), inputs_);
    if (motor_link_) motor_link_->update(std::chrono::milliseconds(0));
  }
  runtime_->shutdown(now_s);
  outputs_.after_step(now_s, std::nan(""), inputs_);  // the shutdown's events
  ROS_INFO(
      "rb5: per frame (wall): conversion %.3f ms, tf %.3f ms, planning step %.3f ms (%zu "
      "steps)",
      inputs_.timings().conversion.mean(), inputs_.timings().resolve.mean(),
      inputs_.timings().planning_step.mean(), inputs_.timings().planning_step.count);
}

int run_node(int argc, char** argv) {
  ros::init(argc, argv, "rb5", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  ros::NodeHandle nh, pnh("~");
  const NodeParams params = read_node_params(pnh);
  Config core = params.config_path.empty() ? Config{} : load_config_yaml(params.config_path);
  if (!params.boundary_m.empty()) {
    ROS_INFO("rb5: exploration boundary from ~boundary: %zu points", params.boundary_m.size() / 2);
    core.explorer.boundary_map.clear();
    for (std::size_t i = 0; i + 1 < params.boundary_m.size(); i += 2) {
      core.explorer.boundary_map.emplace_back(params.boundary_m[i], params.boundary_m[i + 1]);
    }
  }
  RosOutputs outputs(nh, params, core.robot);
  const auto stop = [] { return g_stop_signal != 0; };
  // Under use_sim_time, ROS time is 0 until the first /clock.
  if (!wait_for_ros_time(stop)) return 0;
  RosInputs inputs(nh, params, core, stop);
  validate(core, params.config_path.empty() ? "<defaults>" : params.config_path);
  Rb5Node node(nh, pnh, params, core, inputs, outputs);
  ROS_INFO("rb5: exploring (camera %dx%d, frame '%s', output %s)", core.camera.intrinsics.width_px,
           core.camera.intrinsics.height_px, inputs.camera_frame().c_str(), params.output.c_str());
  node.run();
  ros::WallDuration(0.2).sleep();  // the last messages (the stop) out before the sockets close
  ros::shutdown();
  return 0;
}

}  // namespace
}  // namespace rb5::ros1

int main(int argc, char** argv) {
  try {
    return rb5::ros1::run_node(argc, argv);
  } catch (const std::exception& e) {
    ROS_FATAL("rb5: %s", e.what());
    return 1;
  }
}
