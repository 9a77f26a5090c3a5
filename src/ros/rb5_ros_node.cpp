// rb5_ros_node: the robot runtime (src/robot) on a ROS 1 graph. In: depth image + camera_info
// (or PointCloud2) from the RealSense driver, the pose from tf (RTAB-Map's map -> odom ->
// base_link). Out: /cmd_vel (or the Teensy over the motor link), the explored grid, the plan as
// markers, the coverage stack, the state, events and diagnostics. The teleop services and topic
// are the runtime's local teleop source (ros_teleop.hpp: the LoRa take-over's rules). One thread:
// callbacks, then one runtime step, then the publishers.
// Parameters, topics and frames: docs/ros.md.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <csignal>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "drive/motor_link.hpp"
#include "robot/robot_runtime.hpp"
#include "ros/cmd_vel_output.hpp"
#include "ros/depth_image_conversion.hpp"
#include "ros/explorer_messages.hpp"
#include "ros/node_diagnostics.hpp"
#include "ros/node_params.hpp"
#include "ros/ros_inputs.hpp"
#include "ros/ros_teleop.hpp"
#include "ros/tf_conversion.hpp"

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

// The node's outputs, advertised before it waits for the camera: a subscriber (a recorder, RViz,
// a test's checker) connects while rb5 sets up and misses none of the first decisions.
struct OutputTopics {
  explicit OutputTopics(ros::NodeHandle& nh)
      : grid(nh.advertise<nav_msgs::OccupancyGrid>("rb5/explored", 1, /*latch=*/true)),
        markers(nh.advertise<visualization_msgs::MarkerArray>("rb5/plan_markers", 1)),
        stack(nh.advertise<nav_msgs::Path>("rb5/coverage_stack", 1, true)),
        state(nh.advertise<std_msgs::String>("rb5/state", 10, true)),
        phi(nh.advertise<std_msgs::String>("rb5/chosen_phi", 100)),
        events(nh.advertise<std_msgs::String>("rb5/events", 100)),
        diag(nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10)) {}
  ros::Publisher grid, markers, stack, state, phi, events, diag;
};

class Rb5Node {
 public:
  Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params, const Config& core,
          RosInputs& inputs, OutputTopics& topics);
  void run();

 private:
  void step(double now_s);
  void publish_plan(double now_s);
  void publish_state(double now_s);
  void publish_events();
  bool on_request(TeleopRequest request, std_srvs::Trigger::Response& res);

  NodeParams params_;
  Config core_;
  RosInputs& inputs_;
  std::unique_ptr<MotorLink> motor_link_;
  std::unique_ptr<robot::MotorOutput> output_;
  radio::TeleopStateMachine teleop_;
  robot::EventLog log_{nullptr, 1000};
  std::unique_ptr<robot::RobotRuntime> runtime_;

  OutputTopics& topics_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  std::size_t planned_ = 0;
  double planning_period_s_ = 0.0;  ///< the runtime's RuntimeOptions::planning_period_s
  std::size_t events_published_ = 0;
  double next_grid_s_ = 0.0, next_diag_s_ = 0.0, next_state_s_ = 0.0;
};

Rb5Node::Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params,
                 const Config& core, RosInputs& inputs, OutputTopics& topics)
    : params_(params),
      core_(core),
      inputs_(inputs),
      teleop_(ros_teleop_config(params.teleop_command_lifetime_s, params.teleop_quiet_timeout_s,
                                core.robot)),
      topics_(topics) {
  if (params_.output == "motor_link") {
    MotorLinkOptions options;
    options.serial.device = params_.serial_device;
    options.serial.baud = params_.serial_baud;
    motor_link_ = std::make_unique<MotorLink>(options);
    output_ = std::make_unique<robot::MotorLinkOutput>(*motor_link_);
  } else {
    output_ = std::make_unique<CmdVelOutput>(
        nh.advertise<geometry_msgs::Twist>(params_.cmd_vel_topic, 1));
  }
  robot::RuntimeOptions options;
  options.control_period_s = 1.0 / params_.control_rate_hz;
  options.planning_period_s = params_.min_planning_interval_s > 0.0
                                  ? params_.min_planning_interval_s
                                  : core_.explorer.planning_period_s;
  planning_period_s_ = options.planning_period_s;
  runtime_ = std::make_unique<robot::RobotRuntime>(core_, inputs_.sensor(), inputs_.pose(),
                                                   *output_, log_, options);
  // Autonomy drives until a ROS teleop takes over (the state machine itself boots holding).
  teleop_.on_message(radio::ModeCommand{radio::TeleopMode::autonomous}, ros::Time::now().toSec());
  runtime_->set_local_teleop(&teleop_);

  subs_.push_back(nh.subscribe<geometry_msgs::Twist>(
      "rb5/teleop/cmd_vel", 1,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [this](const geometry_msgs::Twist::ConstPtr& t) {
            const auto drive = drive_from_twist(t->linear.x, t->angular.z, core_.robot);
            if (!drive) {
              ROS_WARN_THROTTLE(2.0, "rb5: rb5/teleop/cmd_vel is not finite: ignored");
              return;
            }
            teleop_.on_message(*drive, ros::Time::now().toSec());
          })));
  auto service = [&](TeleopRequest request) {
    services_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            to_string(request),
            [this, request](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              return on_request(request, res);
            }));
  };
  for (auto request : {TeleopRequest::kTakeOver, TeleopRequest::kHandBack, TeleopRequest::kHold,
                       TeleopRequest::kEstop, TeleopRequest::kReleaseEstop}) {
    service(request);
  }
}

bool Rb5Node::on_request(TeleopRequest request, std_srvs::Trigger::Response& res) {
  const radio::AckStatus ack =
      teleop_.on_message(teleop_message(request), ros::Time::now().toSec());
  const radio::TeleopMode mode = teleop_.output().mode;
  res.success = ack == radio::AckStatus::accepted;
  res.message = res.success ? std::string("mode ") + radio::to_string(mode)
                            : std::string("e-stop latched: call release_estop first");
  log_.write(ros::Time::now().toSec(), "ros_teleop",
             {{"requested", to_string(request)},
              {"ack", radio::to_string(ack)},
              {"mode", radio::to_string(mode)}});
  return true;
}

void Rb5Node::step(double now_s) {
  inputs_.before_step(now_s, *runtime_, planning_period_s_);
  const auto t1 = std::chrono::steady_clock::now();
  runtime_->step(now_s);
  const double step_ms = wall_ms_since(t1);
  if (runtime_->counters().planning_steps != planned_) {
    planned_ = runtime_->counters().planning_steps;
    inputs_.timings().planning_step.add(step_ms);
    publish_plan(now_s);
  }
  if (now_s >= next_grid_s_) {
    topics_.grid.publish(occupancy_grid(runtime_->explorer().explored(), params_.sources.map_frame,
                                        ros::Time(now_s)));
    next_grid_s_ = now_s + params_.grid_period_s;
  }
  if (now_s >= next_state_s_) publish_state(now_s);
  if (now_s >= next_diag_s_) {
    topics_.diag.publish(node_diagnostics(*runtime_, inputs_.counters(), inputs_.problems(),
                                          inputs_.timings(), teleop_.output().mode, *output_,
                                          ros::Time(now_s)));
    next_diag_s_ = now_s + params_.diagnostics_period_s;
  }
  publish_events();
}

void Rb5Node::publish_plan(double now_s) {
  const Explorer& explorer = runtime_->explorer();
  const ros::Time stamp(now_s);
  topics_.markers.publish(plan_markers(explorer, params_.sources.map_frame, stamp));
  topics_.stack.publish(
      coverage_stack_path(explorer.coverage_stack(), params_.sources.map_frame, stamp));
  if (explorer.output().new_phi) {
    std_msgs::String msg;
    char head[64];
    std::snprintf(head, sizeof head, "%.3f ", inputs_.last_stamp_s());
    msg.data = head + describe(explorer.output().phi);
    topics_.phi.publish(msg);
  }
  publish_state(now_s);
}

void Rb5Node::publish_state(double now_s) {
  std_msgs::String msg;
  msg.data = state_json(*runtime_, inputs_.counters(), teleop_.output().mode, now_s);
  topics_.state.publish(msg);
  next_state_s_ = now_s + params_.state_period_s;
}

void Rb5Node::publish_events() {
  const std::size_t total = log_.total();
  const auto& recent = log_.recent();
  const std::size_t fresh = std::min(total - events_published_, recent.size());
  for (std::size_t i = recent.size() - fresh; i < recent.size(); ++i) {
    std_msgs::String msg;
    msg.data = recent[i].dump();
    topics_.events.publish(msg);
    if (recent[i].value("event", "") == "help_request")
      ROS_WARN("rb5: help request: %s", msg.data.c_str());
  }
  events_published_ = total;
}

void Rb5Node::run() {
  ros::CallbackQueue& queue = *ros::getGlobalCallbackQueue();
  double now_s = ros::Time::now().toSec();
  while (ros::ok() && !g_stop_signal) {
    queue.callAvailable(ros::WallDuration(0.002));
    now_s = ros::Time::now().toSec();
    step(now_s);
    if (motor_link_) motor_link_->update(std::chrono::milliseconds(0));
  }
  runtime_->shutdown(now_s);
  publish_events();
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
  OutputTopics topics(nh);
  const auto stop = [] { return g_stop_signal != 0; };
  // Under use_sim_time, ROS time is 0 until the first /clock.
  if (!wait_for_ros_time(stop)) return 0;
  RosInputs inputs(nh, params, core, stop);
  validate(core, params.config_path.empty() ? "<defaults>" : params.config_path);
  Rb5Node node(nh, pnh, params, core, inputs, topics);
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
