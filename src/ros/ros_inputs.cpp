#include "ros/ros_inputs.hpp"

#include <ros/callback_queue.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>

#include <chrono>
#include <stdexcept>

#include "ros/depth_image_conversion.hpp"
#include "ros/tf_conversion.hpp"

namespace rb5::ros1 {
namespace {

double wall_ms_since(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The first message on `topic`, or nothing when stopped first.
template <typename Message>
typename Message::ConstPtr wait_for_first(ros::NodeHandle& nh, const std::string& topic,
                                          const std::function<bool()>& stop) {
  typename Message::ConstPtr first;
  ros::CallbackQueue queue;
  ros::SubscribeOptions options;
  options.template init<Message>(topic, 1, [&first](const typename Message::ConstPtr& m) {
    if (!first) first = m;
  });
  options.callback_queue = &queue;
  ros::Subscriber sub = nh.subscribe(options);
  while (!first && !stop() && ros::ok()) queue.callAvailable(ros::WallDuration(0.05));
  return first;
}

// The camera's frame and intrinsics from its first message (camera_info, or the first cloud).
struct CameraFirstSight {
  std::string frame_id;
  std::optional<CameraIntrinsics> intrinsics;  ///< depth images only
};

CameraFirstSight wait_for_camera(ros::NodeHandle& nh, const NodeParams& p,
                                 const std::function<bool()>& stop) {
  CameraFirstSight out;
  ROS_INFO("rb5: waiting for the camera on %s",
           (p.cloud_topic.empty() ? p.camera_info_topic : p.cloud_topic).c_str());
  if (!p.cloud_topic.empty()) {
    auto cloud = wait_for_first<sensor_msgs::PointCloud2>(nh, p.cloud_topic, stop);
    if (!cloud) throw std::runtime_error("stopped before the first point cloud");
    out.frame_id = cloud->header.frame_id;
    return out;
  }
  auto info = wait_for_first<sensor_msgs::CameraInfo>(nh, p.camera_info_topic, stop);
  if (!info) throw std::runtime_error("stopped before the first camera_info");
  const IntrinsicsConversion k = intrinsics_from_camera_info(*info);
  if (!k.intrinsics) throw std::runtime_error(p.camera_info_topic + ": " + k.error);
  out.frame_id = info->header.frame_id;
  out.intrinsics = k.intrinsics;
  return out;
}

// Whether tf has base -> frame, polled for up to `wait_s` of wall time. Not tf2's own timeout:
// it sleeps on ROS time, and a simulator that holds its clock until the camera has a subscriber
// (which comes only after the mount) would never let it end.
bool wait_for_transform(const tf2_ros::Buffer& tf, const std::string& base,
                        const std::string& frame, double wait_s, const std::function<bool()>& stop,
                        std::string* error) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_s);
  for (;;) {
    if (tf.canTransform(base, frame, ros::Time(0), error)) return true;
    if (ros::WallTime::now() >= until || stop() || !ros::ok()) return false;
    ros::WallDuration(0.01).sleep();
  }
}

// The camera mount from tf (base_link -> the camera's frame) when published, else the config's.
void apply_camera_mount(const tf2_ros::Buffer& tf, const NodeParams& p, const std::string& frame_id,
                        Config& core, RosSourceConfig& sources, const std::function<bool()>& stop) {
  if (p.camera_mount == "config") return;
  std::string error;
  if (!frame_id.empty() &&
      wait_for_transform(tf, p.sources.base_frame, frame_id, p.camera_mount_wait_s, stop, &error)) {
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
                             " s (wall clock): " + error);
  }
  ROS_INFO("rb5: no tf %s -> '%s': the camera mount from the config's camera.extrinsics",
           p.sources.base_frame.c_str(), frame_id.c_str());
}

}  // namespace

bool wait_for_ros_time(const std::function<bool()>& stop) {
  while (!ros::Time::isValid() && !stop() && ros::ok()) ros::WallDuration(0.01).sleep();
  return ros::Time::isValid();
}

RosInputs::RosInputs(ros::NodeHandle& nh, const NodeParams& params, Config& core,
                     const std::function<bool()>& stop) {
  const CameraFirstSight camera = wait_for_camera(nh, params, stop);
  if (camera.intrinsics) core.camera.intrinsics = *camera.intrinsics;
  core.camera.depth_scale_m = params.sources.depth_unit_m;
  RosSourceConfig sources = params.sources;
  apply_camera_mount(tf_, params, camera.frame_id, core, sources, stop);
  camera_frame_ = camera.frame_id;
  sensor_.emplace(tf_, sources, core.camera.intrinsics, problems_);
  pose_.emplace(tf_, sources, problems_);

  auto timed = [this](auto handler) {
    return [this, handler](const auto& msg) {
      const auto t0 = std::chrono::steady_clock::now();
      ((*sensor_).*handler)(msg);
      timings_.conversion.add(wall_ms_since(t0));
    };
  };
  RosSensorSource* sensor = &*sensor_;
  if (params.cloud_topic.empty()) {
    subs_.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        params.camera_info_topic, 2, &RosSensorSource::on_camera_info, sensor));
    subs_.push_back(
        nh.subscribe<sensor_msgs::Image>(params.depth_topic, 2,
                                         boost::function<void(const sensor_msgs::Image::ConstPtr&)>(
                                             timed(&RosSensorSource::on_depth_image))));
  } else {
    subs_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
        params.cloud_topic, 2,
        boost::function<void(const sensor_msgs::PointCloud2::ConstPtr&)>(
            timed(&RosSensorSource::on_point_cloud))));
  }
  if (!params.rtabmap_info_topic.empty()) {
    subs_.push_back(nh.subscribe<RawMessage>(params.rtabmap_info_topic, 10,
                                             &RosPoseSource::on_rtabmap_info, &*pose_));
  }
}

void RosInputs::before_step(double now_s, const robot::RobotRuntime& runtime,
                            double planning_period_s) {
  // The runtime planned in the previous step (when its planning thread is on: it finished then).
  if (runtime.counters().planning_steps != planned_) {
    planned_ = runtime.counters().planning_steps;
    last_plan_s_ = last_step_s_;
  }
  last_step_s_ = now_s;
  const auto t0 = std::chrono::steady_clock::now();
  if (now_s - last_plan_s_ >= planning_period_s) {
    if (auto p = sensor_->resolve(now_s)) pose_->push_frame_pose(*p);
  }
  timings_.resolve.add(wall_ms_since(t0));
}

double RosInputs::latest_pose_stamp_s() const {
  const auto latest =
      lookup_pose(tf_, sensor_->config().map_frame, sensor_->config().base_frame, 0.0);
  return latest ? latest->stamp_s : -1e300;
}

}  // namespace rb5::ros1
