// rb5_sim_node: the simulator (src/sim) as the sensors a real robot's ROS graph has. It publishes
// the simulated D435 as realsense2_camera does (/camera/depth/image_rect_raw 16UC1 in mm,
// /camera/depth/camera_info, frame camera_depth_optical_frame under camera_link), the pose as
// RTAB-Map does (tf map -> odom -> base_link: odom follows the body, map -> odom carries the
// SLAM error and jumps at loop closures), the simulated time on /clock (use_sim_time), and drives
// the simulated body with /cmd_vel (zero when it is older than cmd_vel_timeout_s). The truth for
// tests: /rb5_sim/coverage (std_msgs/Float64), /rb5_sim/collisions (std_msgs/Int32),
// /rb5_sim/status (JSON, latched, at the end). Exits after max_time_s of simulated time.
//
// The person at the base station, as `rb5 explore` scripts it (sim::ScriptedOperator, `~person`):
// when the rb5 node asks for help (a help_request on rb5/events) it looks at the true map, takes
// over (take_over on the node's rb5/teleop/request), drives with rb5/teleop/cmd_vel (its
// joystick, through the rb5 node's teleop rules to /cmd_vel) and hands back (hand_back). Topics,
// not the node's services, so that a rosbag of the run holds the take-over too.
//
// Lock-step (`~lock_step`, with the rb5 node's ~lock_step): at each control tick the simulator
// publishes tf, the frame when due and the person's messages, waits until the node's
// rb5/lock_step says it has taken them, publishes /clock, and waits until the node has stepped at
// that time; the body then drives on the node's command as rb5/lock_step repeats it (its /cmd_vel
// Twist, which on its own topic could come late). So the graph decides the same however slow the
// computer is; the real-time factor is then a top speed. The waits are on the wall clock, only
// against a node that died (`~lock_step_timeout_s`).
//
// The robot's planning computer is simulated as `rb5 explore` simulates it (sim::ComputeModel,
// the same seed): a frame the busy computer would not plan on is not published (nor counted by
// the coverage truth, as in sim::Simulation), and a published frame arrives its latency after
// its stamp (the capture time). So the graph runs the world `rb5 explore` runs; busy_probability
// and latency_s 0 leave the timing to the real computer alone.
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "ros/param_range.hpp"
#include "ros/tf_conversion.hpp"
#include "sim/collision_map.hpp"
#include "sim/compute_model.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/depth_camera.hpp"
#include "sim/pose_source.hpp"
#include "sim/reachable_space.hpp"
#include "sim/scripted_operator.hpp"
#include "sim/sim_setup.hpp"
#include "sim/skid_steer_robot.hpp"
#include "sim/world_loader.hpp"
#include "sim/world_paths.hpp"

namespace rb5::ros1 {
namespace {

struct SimParams {
  std::string world = "hallway-loop";
  std::string config_path;
  std::string pose = "slam";  ///< slam | perfect
  int seed = 1;
  double max_time_s = 120.0;     ///< [s; 1 .. 1e6]
  double realtime_factor = 1.0;  ///< simulated seconds per wall second [0.1 .. 50]
  /// Depth frames, one planning step each (the compute model's planning rate) [Hz; 0.5 .. 10].
  double frame_rate_hz = 2.0;
  double control_rate_hz = 20.0;   ///< tf, /clock and the body's command [Hz; 5 .. 200]
  double cmd_vel_timeout_s = 0.5;  ///< [s; 0.05 .. 5]
  double physics_dt_s = 0.01;
  /// Before the first depth frame: /clock, tf and camera_info only, so that nodes (and a rosbag
  /// replay into a fresh node) are up before the first frame [s of sim time; 0 .. 60].
  double preroll_s = 2.0;
  /// Hold the clock at its start until this many subscribers are on the depth topic and /tf
  /// (the rb5 node and rosbag record: nothing is missed) [0 .. 100].
  int wait_for_subscribers = 0;
  /// The simulated planning computer, as `rb5 explore --busy --latency` (the same defaults): the
  /// chance per frame that a busy period (mean 1 s) starts, in which no frame is published
  /// [0 .. 1]; a frame's mean delay from its stamp to its publication [s; 0 .. 0.25], jitter
  /// +- 0.6 of it (rb5 explore's): at most 0.4 s, inside the rb5 node's frame age limit (0.5 s).
  double busy_probability = sim::ComputeModelConfig{}.busy_probability;
  double latency_s = sim::ComputeModelConfig{}.latency_mean_s;
  /// The scripted person answers the rb5 node's help requests (as in `rb5 explore`).
  bool person = true;
  /// The rb5 node's name: its topics (<rb5_node>/events, <rb5_node>/teleop/cmd_vel,
  /// <rb5_node>/teleop/request, <rb5_node>/lock_step) with the default remappings.
  std::string rb5_node = "/rb5";
  /// Hold the clock each tick until the rb5 node has stepped on it (see above).
  bool lock_step = false;
  /// A lock-step wait longer than this (wall clock) means the node is gone: the simulator stops
  /// with an error [s; 1 .. 600].
  double lock_step_timeout_s = 60.0;
};

/// The rb5 node's rb5/lock_step (ros_outputs.cpp).
struct LockStepAck {
  double t_s = -1e300;
  std::size_t frames_in = 0;
  std::size_t teleop_in = 0;
  double tf_s = -1e300;
  WheelCommand command;
  std::size_t help_requests = 0;
};

/// ROS time 0 means "not set" (use_sim_time nodes wait for a valid time): start after it.
constexpr double kStartTimeS = 1.0;

SimParams read_params(const ros::NodeHandle& nh) {
  SimParams p;
  nh.param("world", p.world, p.world);
  nh.param("config", p.config_path, p.config_path);
  nh.param("pose", p.pose, p.pose);
  nh.param("seed", p.seed, p.seed);
  nh.param("max_time_s", p.max_time_s, p.max_time_s);
  nh.param("realtime_factor", p.realtime_factor, p.realtime_factor);
  nh.param("frame_rate_hz", p.frame_rate_hz, p.frame_rate_hz);
  nh.param("control_rate_hz", p.control_rate_hz, p.control_rate_hz);
  nh.param("cmd_vel_timeout_s", p.cmd_vel_timeout_s, p.cmd_vel_timeout_s);
  nh.param("preroll_s", p.preroll_s, p.preroll_s);
  nh.param("wait_for_subscribers", p.wait_for_subscribers, p.wait_for_subscribers);
  nh.param("busy_probability", p.busy_probability, p.busy_probability);
  nh.param("latency_s", p.latency_s, p.latency_s);
  nh.param("person", p.person, p.person);
  nh.param("rb5_node", p.rb5_node, p.rb5_node);
  nh.param("lock_step", p.lock_step, p.lock_step);
  nh.param("lock_step_timeout_s", p.lock_step_timeout_s, p.lock_step_timeout_s);
  if (p.pose != "slam" && p.pose != "perfect") {
    throw std::invalid_argument("rb5_sim_node: ~pose = '" + p.pose + "' is not slam or perfect");
  }
  check_param_range("rb5_sim_node", "seed", p.seed, 0, 2147483647);
  check_param_range("rb5_sim_node", "max_time_s", p.max_time_s, 1.0, 1e6);
  check_param_range("rb5_sim_node", "realtime_factor", p.realtime_factor, 0.1, 50.0);
  check_param_range("rb5_sim_node", "frame_rate_hz", p.frame_rate_hz, 0.5, 10.0);
  check_param_range("rb5_sim_node", "control_rate_hz", p.control_rate_hz, 5.0, 200.0);
  check_param_range("rb5_sim_node", "cmd_vel_timeout_s", p.cmd_vel_timeout_s, 0.05, 5.0);
  check_param_range("rb5_sim_node", "preroll_s", p.preroll_s, 0.0, 60.0);
  check_param_range("rb5_sim_node", "wait_for_subscribers", p.wait_for_subscribers, 0, 100);
  check_param_range("rb5_sim_node", "busy_probability", p.busy_probability, 0.0, 1.0);
  check_param_range("rb5_sim_node", "latency_s", p.latency_s, 0.0, 0.25);
  check_param_range("rb5_sim_node", "lock_step_timeout_s", p.lock_step_timeout_s, 1.0, 600.0);
  return p;
}

// rb5 explore's planning computer (src/cli/explore_command.cpp: jitter 0.6 x the latency).
sim::ComputeModelConfig compute_config(const SimParams& p) {
  sim::ComputeModelConfig c;
  c.planning_rate_hz = p.frame_rate_hz;
  c.latency_mean_s = p.latency_s;
  c.latency_jitter_s = 0.6 * p.latency_s;
  c.busy_probability = p.busy_probability;
  return c;
}

geometry_msgs::TransformStamped stamped(const geometry_msgs::Transform& t,
                                        const std::string& parent, const std::string& child,
                                        const ros::Time& stamp) {
  geometry_msgs::TransformStamped s;
  s.header.frame_id = parent;
  s.header.stamp = stamp;
  s.child_frame_id = child;
  s.transform = t;
  return s;
}

// The RealSense driver's tree: base_link -> camera_link (the mount; x forward, z up) ->
// camera_depth_frame (same axes) -> camera_depth_optical_frame (z forward, x right, y down).
tf2_msgs::TFMessage camera_tree(const CameraExtrinsics& e) {
  geometry_msgs::Transform optical = transform_from_extrinsics({0, 0, 0, 0, 0});
  CameraExtrinsics level = e;  // camera_link: the mount's position, pitch and yaw
  geometry_msgs::Transform link = transform_from_extrinsics(level);
  // transform_from_extrinsics gives base -> optical; camera_link = base -> optical * optical^-1.
  tf2::Quaternion q_link(link.rotation.x, link.rotation.y, link.rotation.z, link.rotation.w);
  tf2::Quaternion q_opt(optical.rotation.x, optical.rotation.y, optical.rotation.z,
                        optical.rotation.w);
  const tf2::Quaternion q_mount = q_link * q_opt.inverse();
  link.rotation.x = q_mount.x();
  link.rotation.y = q_mount.y();
  link.rotation.z = q_mount.z();
  link.rotation.w = q_mount.w();
  geometry_msgs::Transform identity;
  identity.rotation.w = 1.0;
  tf2_msgs::TFMessage tree;
  const ros::Time t0(0);
  tree.transforms.push_back(stamped(link, "base_link", "camera_link", t0));
  tree.transforms.push_back(stamped(identity, "camera_link", "camera_depth_frame", t0));
  tree.transforms.push_back(
      stamped(optical, "camera_depth_frame", "camera_depth_optical_frame", t0));
  return tree;
}

sensor_msgs::CameraInfo camera_info(const CameraConfig& camera) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = "camera_depth_optical_frame";
  const auto& k = camera.intrinsics;
  info.width = static_cast<std::uint32_t>(k.width_px);
  info.height = static_cast<std::uint32_t>(k.height_px);
  info.distortion_model = "plumb_bob";
  info.D = {0, 0, 0, 0, 0};
  info.K = {k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx_px, 0, k.cx_px, 0, 0, k.fy_px, k.cy_px, 0, 0, 0, 1, 0};
  return info;
}

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, const SimParams& p, const Config& core, const sim::World& world);
  void run();

 private:
  /// One control tick; its /clock goes out at `due` (wall clock) at the earliest.
  void tick(const std::chrono::steady_clock::time_point& due);
  void capture_frame(const ros::Time& stamp);
  void publish_frame();
  void publish_pose(const ros::Time& stamp);
  void publish_status(bool final_status);
  void wait_for_subscribers();
  void person_tick();
  void request_rb5(const char* request);
  /// Lock-step: serves callbacks until the latest rb5/lock_step satisfies `ready`.
  void wait_for_rb5(const char* what, const std::function<bool(const LockStepAck&)>& ready);

  SimParams p_;
  Config core_;
  const sim::World& world_;
  sim::CollisionMap collision_;
  sim::ReachableSpace reachable_;
  sim::CoverageTracker coverage_;
  sim::DepthCamera camera_;
  sim::SkidSteerRobot robot_;
  sim::PoseSource pose_;
  sim::ComputeModel compute_;
  sim::ScriptedOperator person_;
  std::optional<sensor_msgs::Image> pending_image_;  ///< captured, out at compute_.ready_at_s()
  ros::Publisher clock_pub_, tf_pub_, tf_static_pub_, image_pub_, info_pub_, coverage_pub_,
      collisions_pub_, status_pub_;
  ros::Subscriber cmd_sub_, events_sub_, lock_step_sub_;
  ros::Publisher teleop_pub_, request_pub_;
  std::optional<LockStepAck> ack_;
  std::size_t teleop_out_ = 0;
  std::size_t teleop_requests_ = 0;  ///< of teleop_out_, on rb5/teleop/request
  ros::Publisher tick_pub_;
  std::size_t help_requests_seen_ = 0;
  bool help_pending_ = false;
  bool person_driving_ = false;
  bool nothing_left_ = false;
  int help_requests_ = 0;
  int interventions_ = 0;
  WheelCommand command_;
  double command_t_s_ = -1e300;
  double t_s_ = 0.0;
  long tick_ = 0;
  double next_frame_s_ = 0.0;
  double distance_m_ = 0.0;
  std::size_t frames_ = 0;
};

SimNode::SimNode(ros::NodeHandle& nh, const SimParams& p, const Config& core,
                 const sim::World& world)
    : p_(p),
      core_(core),
      world_(world),
      collision_(world.grid, core.robot),
      reachable_(sim::reachable_space_for(world, collision_, core)),
      coverage_(sim::coverage_tracker_for(world, reachable_, core)),
      camera_(core.camera, sim::DepthNoiseConfig{},
              sim::sim_seeds(static_cast<std::uint64_t>(p.seed)).camera),
      robot_(collision_, core.robot, sim::SlipConfig{}, world.start_map,
             sim::sim_seeds(static_cast<std::uint64_t>(p.seed)).body),
      pose_(p.pose == "perfect" ? sim::PoseMode::kPerfect : sim::PoseMode::kSlam,
            sim::SlamDriftConfig{}, world.start_map,
            sim::sim_seeds(static_cast<std::uint64_t>(p.seed)).pose),
      compute_(compute_config(p), sim::sim_seeds(static_cast<std::uint64_t>(p.seed)).compute),
      person_(collision_, reachable_, sim::OperatorConfig{}) {
  camera_.set_blocking_height(core.robot.clearance_m);
  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  tf_static_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, /*latch=*/true);
  image_pub_ = nh.advertise<sensor_msgs::Image>("/camera/depth/image_rect_raw", 2);
  info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 2, true);
  coverage_pub_ = nh.advertise<std_msgs::Float64>("/rb5_sim/coverage", 10, true);
  collisions_pub_ = nh.advertise<std_msgs::Int32>("/rb5_sim/collisions", 10, true);
  status_pub_ = nh.advertise<std_msgs::String>("/rb5_sim/status", 1, true);
  cmd_sub_ = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 10,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [this](const geometry_msgs::Twist::ConstPtr& t) {
            if (p_.lock_step) return;  // the command comes with rb5/lock_step
            command_ = {t->linear.x, t->angular.z};
            command_t_s_ = t_s_;  // on the simulated clock
          }));
  if (p_.lock_step) {
    tick_pub_ = nh.advertise<std_msgs::String>("/rb5_sim/tick", 100);
    lock_step_sub_ = nh.subscribe<std_msgs::String>(
        p_.rb5_node + "/lock_step", 100,
        boost::function<void(const std_msgs::String::ConstPtr&)>(
            [this](const std_msgs::String::ConstPtr& m) {
              const auto j = nlohmann::json::parse(m->data, nullptr, false);
              if (j.is_discarded()) throw std::runtime_error("rb5/lock_step: not JSON: " + m->data);
              LockStepAck a;
              a.t_s = j.at("t_s").get<double>();
              a.frames_in = j.at("frames_in").get<std::size_t>();
              a.teleop_in = j.at("teleop_in").get<std::size_t>();
              a.tf_s = j.at("tf_s").get<double>();
              a.command = {j.at("linear_mps").get<double>(), j.at("angular_radps").get<double>()};
              a.help_requests = j.at("help_requests").get<std::size_t>();
              ack_ = a;
            }));
  }
  if (p_.person) {
    teleop_pub_ = nh.advertise<geometry_msgs::Twist>(p_.rb5_node + "/teleop/cmd_vel", 10);
    request_pub_ = nh.advertise<std_msgs::String>(p_.rb5_node + "/teleop/request", 10);
    if (!p_.lock_step)
      events_sub_ = nh.subscribe<std_msgs::String>(
          p_.rb5_node + "/events", 100,
          boost::function<void(const std_msgs::String::ConstPtr&)>(
              [this](const std_msgs::String::ConstPtr& m) {
                const auto event = nlohmann::json::parse(m->data, nullptr, false);
                if (!event.is_discarded() && event.value("event", "") == "help_request")
                  help_pending_ = true;
              }));
  }
  tf_static_pub_.publish(camera_tree(core.camera.extrinsics));
  // Latched before the first frame: a node can set itself up from it (the driver does the same).
  sensor_msgs::CameraInfo info = camera_info(core_.camera);
  info.header.stamp = ros::Time(kStartTimeS);
  info_pub_.publish(info);
}

void SimNode::publish_pose(const ros::Time& stamp) {
  // odom -> base_link: the body's true motion (odometry drift is folded into map -> odom).
  const Pose2& truth = robot_.pose_map();
  const Pose2 map_to_odom = pose_.estimate_map().compose(truth.inverse());
  tf2_msgs::TFMessage msg;
  msg.transforms.push_back(stamped(transform_from_pose(map_to_odom), "map", "odom", stamp));
  msg.transforms.push_back(stamped(transform_from_pose(truth), "odom", "base_link", stamp));
  tf_pub_.publish(msg);
}

// A frame the simulated computer takes (sim::Simulation::planning_tick): rendered and counted by
// the coverage truth now, published when its latency has passed.
void SimNode::capture_frame(const ros::Time& stamp) {
  if (!compute_.start_step(t_s_)) return;  // busy: not taken
  const DepthImageView view = camera_.render(world_.grid, robot_.pose_map());
  coverage_.observe(camera_);
  sensor_msgs::Image& img = pending_image_.emplace();
  img.header.stamp = stamp;
  img.header.frame_id = "camera_depth_optical_frame";
  img.encoding = "16UC1";
  img.width = static_cast<std::uint32_t>(view.width_px);
  img.height = static_cast<std::uint32_t>(view.height_px);
  img.step = img.width * 2;
  img.data.resize(std::size_t{img.step} * img.height);
  std::memcpy(img.data.data(), view.data, img.data.size());
}

void SimNode::publish_frame() {
  compute_.finish_step();
  sensor_msgs::CameraInfo info = camera_info(core_.camera);
  info.header.stamp = pending_image_->header.stamp;
  info_pub_.publish(info);
  image_pub_.publish(*pending_image_);
  pending_image_.reset();
  ++frames_;
}

void SimNode::publish_status(bool final_status) {
  std_msgs::Float64 c;
  c.data = coverage_.coverage();
  coverage_pub_.publish(c);
  std_msgs::Int32 n;
  n.data = robot_.collisions();
  collisions_pub_.publish(n);
  if (!final_status) return;
  std_msgs::String s;
  s.data = nlohmann::json{{"world", world_.name},
                          {"sim_time_s", t_s_ - p_.preroll_s},
                          {"coverage", coverage_.coverage()},
                          {"collisions", robot_.collisions()},
                          {"loop_closures", pose_.loop_closures()},
                          {"distance_m", distance_m_},
                          {"frames", frames_},
                          {"frames_not_taken", compute_.skipped_steps()},
                          {"help_requests", help_requests_},
                          {"interventions", interventions_},
                          {"nothing_left", nothing_left_},
                          {"pose_true",
                           {{"x_m", robot_.pose_map().x_m},
                            {"y_m", robot_.pose_map().y_m},
                            {"yaw_rad", robot_.pose_map().yaw_rad}}}}
               .dump();
  status_pub_.publish(s);
}

// A request to the rb5 node's ROS teleop, on its rb5/teleop/request (its answer is on
// rb5/events: an e-stop refuses a take-over).
void SimNode::request_rb5(const char* request) {
  std_msgs::String msg;
  msg.data = request;
  request_pub_.publish(msg);
  ++teleop_out_;
  ++teleop_requests_;
  // Taken before the Twist that may follow in this tick: on two topics they could come to the
  // node in either order (a Twist before the take-over is not a manual command).
  if (p_.lock_step) {
    wait_for_rb5("the teleop request",
                 [&](const LockStepAck& a) { return a.teleop_in >= teleop_out_; });
  }
}

void SimNode::wait_for_rb5(const char* what, const std::function<bool(const LockStepAck&)>& ready) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(p_.lock_step_timeout_s));
  while (!(ack_ && ready(*ack_))) {
    if (!ros::ok()) return;
    if (Clock::now() > deadline) {
      throw std::runtime_error(
          std::string("lock-step: the rb5 node (") + p_.rb5_node + "/lock_step) did not confirm " +
          what + " at t = " + std::to_string(t_s_) + " s within ~lock_step_timeout_s (wall)");
    }
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.001));
  }
}

// As sim::Simulation: a help request (while nobody drives) makes the person take over if there
// is anything left to see; it drives until its target is reached (or it gives up), then hands
// back. Its joystick goes out at the control rate (it changes at the radio's command rate).
void SimNode::person_tick() {
  if (help_pending_ && !person_driving_) {
    help_pending_ = false;
    ++help_requests_;
    if (!person_.begin(robot_.pose_map(), coverage_.seen(), t_s_)) {
      nothing_left_ = true;
      ROS_INFO("rb5_sim: help request at %.1f s: the person sees nothing left to explore", t_s_);
    } else {
      request_rb5("take_over");
      person_driving_ = true;
      ++interventions_;
      ROS_INFO("rb5_sim: help request at %.1f s: the person takes over", t_s_);
    }
  }
  help_pending_ = false;  // asked again while driving: already being helped
  if (!person_driving_) return;
  const sim::JoystickCommand js = person_.step(robot_.pose_map(), t_s_);
  if (person_.done()) {
    person_driving_ = false;
    ROS_INFO("rb5_sim: the person hands back at %.1f s after %.1f m%s", t_s_, person_.driven_m(),
             person_.gave_up() ? " (gave up)" : "");
    request_rb5("hand_back");
    return;
  }
  const WheelCommand w = sim::to_wheel_command(js, core_.robot);
  geometry_msgs::Twist twist;
  twist.linear.x = w.linear_mps;
  twist.angular.z = w.angular_radps;
  teleop_pub_.publish(twist);
  ++teleop_out_;
}

void SimNode::tick(const std::chrono::steady_clock::time_point& due) {
  const double dt_control = 1.0 / p_.control_rate_hz;
  const WheelCommand command =
      t_s_ - command_t_s_ <= p_.cmd_vel_timeout_s ? command_ : WheelCommand{};
  const int substeps = std::max(1, static_cast<int>(std::lround(dt_control / p_.physics_dt_s)));
  for (int k = 0; k < substeps; ++k) {
    const auto r = robot_.step(command, dt_control / substeps);
    distance_m_ += r.distance_m;
    if (r.new_collision) ROS_WARN("rb5_sim: collision at t = %.2f s", t_s_);
    pose_.update(robot_.pose_map());
  }
  ++tick_;
  t_s_ = static_cast<double>(tick_) * dt_control;
  const ros::Time stamp(kStartTimeS + t_s_);
  const double stamp_s = stamp.toSec();
  // The tick's pose first, then the clock (after the real-time pause), then what the tick
  // publishes at that time: the node takes a frame or a teleop message at the time it comes out,
  // and in a rosbag of the run they sit just after their /clock, a whole tick before the next.
  publish_pose(stamp);
  if (p_.lock_step) {
    wait_for_rb5("the tick's tf", [&](const LockStepAck& a) { return a.tf_s >= stamp_s - 1e-6; });
  }
  std::this_thread::sleep_until(due);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);
  if (p_.lock_step) {
    wait_for_rb5("a step at the tick's time",
                 [&](const LockStepAck& a) { return a.t_s >= stamp_s - 1e-6; });
    command_ = ack_->command;  // the node's control at this tick drives the next physics step
    command_t_s_ = t_s_;
    if (ack_->help_requests > help_requests_seen_) {
      help_requests_seen_ = ack_->help_requests;
      help_pending_ = true;
    }
  }
  // As sim::Simulation::step(): a finished frame out, then a new one at the frame rate (out in
  // the same tick when its latency is 0).
  if (pending_image_ && t_s_ + 1e-9 >= compute_.ready_at_s()) publish_frame();
  // Not at the end: sim::Simulation stops at max_time before its planning tick there.
  const bool running = t_s_ + 1e-9 < p_.preroll_s + p_.max_time_s;
  if (running && t_s_ + 1e-9 >= p_.preroll_s + next_frame_s_) {
    capture_frame(stamp);
    next_frame_s_ += 1.0 / p_.frame_rate_hz;
    if (pending_image_ && t_s_ + 1e-9 >= compute_.ready_at_s()) publish_frame();
  }
  if (p_.person) person_tick();
  if (p_.lock_step) {
    // The node has taken them and stepped on them (its rb5/lock_step comes after that step).
    wait_for_rb5("the tick's frame and teleop", [&](const LockStepAck& a) {
      return a.frames_in >= frames_ && a.teleop_in >= teleop_out_;
    });
    // What this tick published, in all, for a bag of the run (tests/ros/lock_step_play.py
    // replays it tick by tick: the bag's receive times need not keep a tick's order).
    std_msgs::String manifest;
    manifest.data = nlohmann::json{{"t_s", stamp_s},
                                   {"frames", frames_},
                                   {"teleop_cmd_vel", teleop_out_ - teleop_requests_},
                                   {"teleop_request", teleop_requests_}}
                        .dump();
    tick_pub_.publish(manifest);
  }
  if (tick_ % static_cast<long>(p_.control_rate_hz) == 0) publish_status(false);
}

void SimNode::wait_for_subscribers() {
  const auto n = static_cast<std::uint32_t>(p_.wait_for_subscribers);
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(kStartTimeS);
  // The person's topics too: a message before the node has connected would be lost.
  const std::uint32_t teleop = p_.person ? 1 : 0;
  while (ros::ok() && (image_pub_.getNumSubscribers() < n || tf_pub_.getNumSubscribers() < n ||
                       (p_.person && (teleop_pub_.getNumSubscribers() < teleop ||
                                      request_pub_.getNumSubscribers() < teleop)) ||
                       (p_.lock_step && !ack_))) {
    clock_pub_.publish(clock);
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
}

void SimNode::run() {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  wait_for_subscribers();
  const double dt_control = 1.0 / p_.control_rate_hz;
  while (ros::ok() && t_s_ < p_.preroll_s + p_.max_time_s) {
    // The next tick's clock goes out at its time at the real-time factor (at most that fast).
    tick(start + std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>((t_s_ + dt_control) / p_.realtime_factor)));
    ros::spinOnce();
  }
  publish_status(true);
  ROS_INFO(
      "rb5_sim: %s after %.1f s (after the preroll): coverage %.1f %%, collisions %d, loop "
      "closures %d, distance %.1f m, help requests %d, interventions %d",
      world_.name.c_str(), t_s_ - p_.preroll_s, 100.0 * coverage_.coverage(), robot_.collisions(),
      pose_.loop_closures(), distance_m_, help_requests_, interventions_);
  ros::WallDuration(0.5).sleep();  // latched status out before the node goes
}

int run_sim(int argc, char** argv) {
  ros::init(argc, argv, "rb5_sim");
  ros::NodeHandle nh, pnh("~");
  const SimParams p = read_params(pnh);
  Config core = p.config_path.empty() ? Config{} : load_config_yaml(p.config_path);
  sim::WorldLoadOptions load;
  load.robot = core.robot;
  const sim::World world = sim::load_world(sim::resolve_world_path(p.world), load);
  for (const std::string& w : world.warnings) ROS_WARN("rb5_sim: %s", w.c_str());
  SimNode node(nh, p, core, world);
  ROS_INFO(
      "rb5_sim: %s, %.0f s at %.1fx real time, pose %s, seed %d, computer busy %.2f per frame, "
      "latency %.3f s",
      world.name.c_str(), p.max_time_s, p.realtime_factor, p.pose.c_str(), p.seed,
      p.busy_probability, p.latency_s);
  node.run();
  return 0;
}

}  // namespace
}  // namespace rb5::ros1

int main(int argc, char** argv) {
  try {
    return rb5::ros1::run_sim(argc, argv);
  } catch (const std::exception& e) {
    ROS_FATAL("rb5_sim: %s", e.what());
    return 1;
  }
}
