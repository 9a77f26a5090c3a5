// rb5_ros_node: the robot runtime (src/robot) on a ROS 1 graph. In: depth image + camera_info
// (or PointCloud2) from the RealSense driver, the pose from tf (RTAB-Map's map -> odom ->
// base_link). Out: /cmd_vel (or the Teensy over the motor link), the explored grid, the plan as
// markers, the coverage stack, the state, events and diagnostics. Teleop services narrow what
// reaches the motors. One thread: callbacks, then one runtime step, then the publishers.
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
#include "ros/ros_sources.hpp"
#include "ros/teleop_gate.hpp"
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

// The first message on `topic`, or nothing when stopped first (SIGINT, ROS shut down).
template <typename Message>
typename Message::ConstPtr wait_for_first(ros::NodeHandle& nh, const std::string& topic) {
  typename Message::ConstPtr first;
  ros::CallbackQueue queue;
  ros::SubscribeOptions options;
  options.template init<Message>(topic, 1, [&first](const typename Message::ConstPtr& m) {
    if (!first) first = m;
  });
  options.callback_queue = &queue;
  ros::Subscriber sub = nh.subscribe(options);
  while (!first && !g_stop_signal && ros::ok()) queue.callAvailable(ros::WallDuration(0.05));
  return first;
}

// The camera's frame and intrinsics from its first message (camera_info, or the first cloud).
struct CameraFirstSight {
  std::string frame_id;
  std::optional<CameraIntrinsics> intrinsics;  ///< depth images only
};

CameraFirstSight wait_for_camera(ros::NodeHandle& nh, const NodeParams& p) {
  CameraFirstSight out;
  ROS_INFO("rb5: waiting for the camera on %s",
           (p.cloud_topic.empty() ? p.camera_info_topic : p.cloud_topic).c_str());
  if (!p.cloud_topic.empty()) {
    auto cloud = wait_for_first<sensor_msgs::PointCloud2>(nh, p.cloud_topic);
    if (!cloud) throw std::runtime_error("shut down before the first point cloud");
    out.frame_id = cloud->header.frame_id;
    return out;
  }
  auto info = wait_for_first<sensor_msgs::CameraInfo>(nh, p.camera_info_topic);
  if (!info) throw std::runtime_error("shut down before the first camera_info");
  const IntrinsicsConversion k = intrinsics_from_camera_info(*info);
  if (!k.intrinsics) throw std::runtime_error(p.camera_info_topic + ": " + k.error);
  out.frame_id = info->header.frame_id;
  out.intrinsics = k.intrinsics;
  return out;
}

// The camera mount from tf (base_link -> the camera's frame) when published, else the config's.
void apply_camera_mount(const tf2_ros::Buffer& tf, const NodeParams& p, const std::string& frame_id,
                        Config& core, RosSourceConfig& sources) {
  if (p.camera_mount == "config") return;
  std::string error;
  if (!frame_id.empty() && tf.canTransform(p.sources.base_frame, frame_id, ros::Time(0),
                                           ros::Duration(p.camera_mount_wait_s), &error)) {
    const auto t = tf.lookupTransform(p.sources.base_frame, frame_id, ros::Time(0));
    const ExtrinsicsConversion e = extrinsics_from_transform(t.transform);
    if (!e.extrinsics)
      throw std::runtime_error(p.sources.base_frame + " -> " + frame_id + ": " + e.error);
    core.camera.extrinsics = *e.extrinsics;
    sources.camera_frame = frame_id;
    ROS_INFO(
        "rb5: camera mount from tf %s -> %s: x %.3f y %.3f z %.3f m, pitch %.1f deg down, "
        "yaw %.1f deg",
        p.sources.base_frame.c_str(), frame_id.c_str(), e.extrinsics->x_m, e.extrinsics->y_m,
        e.extrinsics->z_m, rad_to_deg(e.extrinsics->pitch_down_rad),
        rad_to_deg(e.extrinsics->yaw_rad));
    return;
  }
  if (p.camera_mount == "tf") {
    throw std::runtime_error("~camera_mount = tf but no tf " + p.sources.base_frame + " -> '" +
                             frame_id + "' within " + std::to_string(p.camera_mount_wait_s) +
                             " s: " + error);
  }
  ROS_INFO("rb5: no tf %s -> '%s': the camera mount from the config's camera.extrinsics",
           p.sources.base_frame.c_str(), frame_id.c_str());
}

class Rb5Node {
 public:
  Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params, const Config& core,
          const RosSourceConfig& sources, tf2_ros::Buffer& tf);
  void run();

 private:
  void step(double now_s);
  void publish_plan(double now_s);
  void publish_state(double now_s);
  void publish_events();
  bool on_mode(GateMode mode, std_srvs::Trigger::Response& res);

  NodeParams params_;
  Config core_;
  ProblemLog problems_;
  RosSensorSource sensor_;
  RosPoseSource pose_;
  std::unique_ptr<MotorLink> motor_link_;
  std::unique_ptr<robot::MotorOutput> output_;
  std::unique_ptr<TeleopGate> gate_;
  robot::EventLog log_{nullptr, 1000};
  std::unique_ptr<robot::RobotRuntime> runtime_;
  NodeTimings timings_;

  ros::Publisher grid_pub_, markers_pub_, stack_pub_, state_pub_, phi_pub_, events_pub_, diag_pub_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  std::size_t planned_ = 0;
  double planning_period_s_ = 0.0;  ///< the runtime's RuntimeOptions::planning_period_s
  double last_plan_s_ = -1e300;     ///< when the runtime last planned (its own rule)
  std::size_t events_published_ = 0;
  double next_grid_s_ = 0.0, next_diag_s_ = 0.0, next_state_s_ = 0.0;
};

Rb5Node::Rb5Node(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeParams& params,
                 const Config& core, const RosSourceConfig& sources, tf2_ros::Buffer& tf)
    : params_(params),
      core_(core),
      sensor_(tf, sources, core.camera.intrinsics, problems_),
      pose_(tf, sources, problems_) {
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
  gate_ = std::make_unique<TeleopGate>(*output_, params_.teleop_command_lifetime_s);
  robot::RuntimeOptions options;
  options.control_period_s = 1.0 / params_.control_rate_hz;
  options.planning_period_s = params_.min_planning_interval_s > 0.0
                                  ? params_.min_planning_interval_s
                                  : core_.explorer.planning_period_s;
  planning_period_s_ = options.planning_period_s;
  runtime_ = std::make_unique<robot::RobotRuntime>(core_, sensor_, pose_, *gate_, log_, options);

  grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("rb5/explored", 1, /*latch=*/true);
  markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("rb5/plan_markers", 1);
  stack_pub_ = nh.advertise<nav_msgs::Path>("rb5/coverage_stack", 1, true);
  state_pub_ = nh.advertise<std_msgs::String>("rb5/state", 10, true);
  phi_pub_ = nh.advertise<std_msgs::String>("rb5/chosen_phi", 100);
  events_pub_ = nh.advertise<std_msgs::String>("rb5/events", 100);
  diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);

  auto timed = [this](auto handler) {
    return [this, handler](const auto& msg) {
      const auto t0 = std::chrono::steady_clock::now();
      (sensor_.*handler)(msg);
      timings_.conversion.add(wall_ms_since(t0));
    };
  };
  if (params_.cloud_topic.empty()) {
    subs_.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        params_.camera_info_topic, 2, &RosSensorSource::on_camera_info, &sensor_));
    subs_.push_back(
        nh.subscribe<sensor_msgs::Image>(params_.depth_topic, 2,
                                         boost::function<void(const sensor_msgs::Image::ConstPtr&)>(
                                             timed(&RosSensorSource::on_depth_image))));
  } else {
    subs_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
        params_.cloud_topic, 2,
        boost::function<void(const sensor_msgs::PointCloud2::ConstPtr&)>(
            timed(&RosSensorSource::on_point_cloud))));
  }
  if (!params_.rtabmap_info_topic.empty()) {
    subs_.push_back(nh.subscribe<RawMessage>(params_.rtabmap_info_topic, 10,
                                             &RosPoseSource::on_rtabmap_info, &pose_));
  }
  subs_.push_back(nh.subscribe<geometry_msgs::Twist>(
      "rb5/teleop/cmd_vel", 1,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [this](const geometry_msgs::Twist::ConstPtr& t) {
            gate_->set_manual_command({t->linear.x, t->angular.z}, ros::Time::now().toSec());
          })));
  auto service = [&](const std::string& name, auto body) {
    services_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            name, [body](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              return body(res);
            }));
  };
  service("take_over", [this](auto& res) { return on_mode(GateMode::kManual, res); });
  service("hand_back", [this](auto& res) { return on_mode(GateMode::kAutonomous, res); });
  service("hold", [this](auto& res) { return on_mode(GateMode::kHold, res); });
  service("estop", [this](auto& res) { return on_mode(GateMode::kEstop, res); });
  service("release_estop", [this](auto& res) {
    gate_->release_estop();
    res.success = true;
    res.message = std::string("mode ") + to_string(gate_->mode());
    return true;
  });
}

bool Rb5Node::on_mode(GateMode mode, std_srvs::Trigger::Response& res) {
  res.success = gate_->set_mode(mode);
  res.message = res.success ? std::string("mode ") + to_string(mode)
                            : std::string("e-stop latched: call release_estop first");
  log_.write(ros::Time::now().toSec(), "ros_teleop",
             {{"requested", to_string(mode)}, {"mode", to_string(gate_->mode())}});
  return true;
}

void Rb5Node::step(double now_s) {
  gate_->set_time(now_s);
  const auto t0 = std::chrono::steady_clock::now();
  // A frame is handed over only when the runtime will plan on it in this step, so that it is
  // planned with the pose at its own stamp (a frame kept waiting in the runtime would be planned
  // with a later pose, and a replay of the same messages could decide differently).
  if (now_s - last_plan_s_ >= planning_period_s_) {
    if (auto p = sensor_.resolve(now_s)) pose_.push_frame_pose(*p);
  }
  timings_.resolve.add(wall_ms_since(t0));
  const auto t1 = std::chrono::steady_clock::now();
  runtime_->step(now_s);
  const double step_ms = wall_ms_since(t1);
  if (runtime_->counters().planning_steps != planned_) {
    planned_ = runtime_->counters().planning_steps;
    last_plan_s_ = now_s;
    timings_.planning_step.add(step_ms);
    publish_plan(now_s);
  }
  if (now_s >= next_grid_s_) {
    grid_pub_.publish(occupancy_grid(runtime_->explorer().explored(), params_.sources.map_frame,
                                     ros::Time(now_s)));
    next_grid_s_ = now_s + params_.grid_period_s;
  }
  if (now_s >= next_state_s_) publish_state(now_s);
  if (now_s >= next_diag_s_) {
    diag_pub_.publish(node_diagnostics(*runtime_, sensor_.counters(), problems_, timings_,
                                       gate_->mode(), *gate_, ros::Time(now_s)));
    next_diag_s_ = now_s + params_.diagnostics_period_s;
  }
  publish_events();
}

void Rb5Node::publish_plan(double now_s) {
  const Explorer& explorer = runtime_->explorer();
  const ros::Time stamp(now_s);
  markers_pub_.publish(plan_markers(explorer, params_.sources.map_frame, stamp));
  stack_pub_.publish(
      coverage_stack_path(explorer.coverage_stack(), params_.sources.map_frame, stamp));
  if (explorer.output().new_phi) {
    std_msgs::String msg;
    char head[64];
    std::snprintf(head, sizeof head, "%.3f ", sensor_.last_stamp_s());
    msg.data = head + describe(explorer.output().phi);
    phi_pub_.publish(msg);
  }
  publish_state(now_s);
}

void Rb5Node::publish_state(double now_s) {
  std_msgs::String msg;
  msg.data = state_json(*runtime_, sensor_.counters(), gate_->mode(), now_s);
  state_pub_.publish(msg);
  next_state_s_ = now_s + 1.0;
}

void Rb5Node::publish_events() {
  const std::size_t total = log_.total();
  const auto& recent = log_.recent();
  const std::size_t fresh = std::min(total - events_published_, recent.size());
  for (std::size_t i = recent.size() - fresh; i < recent.size(); ++i) {
    std_msgs::String msg;
    msg.data = recent[i].dump();
    events_pub_.publish(msg);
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
      timings_.conversion.mean(), timings_.resolve.mean(), timings_.planning_step.mean(),
      timings_.planning_step.count);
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
  // Under use_sim_time, ROS time is 0 until the first /clock.
  while (!ros::Time::isValid() && !g_stop_signal && ros::ok()) ros::WallDuration(0.01).sleep();
  tf2_ros::Buffer tf(ros::Duration(30.0));
  tf2_ros::TransformListener listener(tf);
  const CameraFirstSight camera = wait_for_camera(nh, params);
  if (camera.intrinsics) core.camera.intrinsics = *camera.intrinsics;
  core.camera.depth_scale_m = params.sources.depth_unit_m;
  RosSourceConfig sources = params.sources;
  apply_camera_mount(tf, params, camera.frame_id, core, sources);
  validate(core, params.config_path.empty() ? "<defaults>" : params.config_path);
  Rb5Node node(nh, pnh, params, core, sources, tf);
  ROS_INFO("rb5: exploring (camera %dx%d, frame '%s', output %s)", core.camera.intrinsics.width_px,
           core.camera.intrinsics.height_px, camera.frame_id.c_str(), params.output.c_str());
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
