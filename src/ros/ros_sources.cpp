#include "ros/ros_sources.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ros/depth_image_conversion.hpp"
#include "ros/param_range.hpp"
#include "ros/point_cloud_conversion.hpp"
#include "ros/rtabmap_info.hpp"
#include "ros/tf_conversion.hpp"

namespace rb5::ros1 {
namespace {

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

}  // namespace

void validate(const RosSourceConfig& c) {
  if (c.map_frame.empty() || c.base_frame.empty()) {
    throw std::invalid_argument("rb5 ROS node: map_frame and base_frame must not be empty");
  }
  check_param_range("rb5 ROS node", "frame_age_limit_s", c.frame_age_limit_s, 0.01, 10.0);
  check_param_range("rb5 ROS node", "tf_wait_s", c.tf_wait_s, 0.0, 5.0);
  check_param_range("rb5 ROS node", "depth_unit_m", c.depth_unit_m, 0.0001, 0.01);
  check_param_range("rb5 ROS node", "closure_merge_s", c.closure_merge_s, 0.0, 10.0);
  validate(c.jump);
}

std::optional<robot::PoseSample> lookup_pose(const tf2_ros::Buffer& tf,
                                             const std::string& map_frame,
                                             const std::string& base_frame, double stamp_s,
                                             std::string* error) {
  try {
    const auto t = tf.lookupTransform(map_frame, base_frame, ros::Time(stamp_s));
    robot::PoseSample s;
    s.pose_map = pose_from_transform(t.transform);
    s.stamp_s = t.header.stamp.toSec();
    if (stamp_s > 0.0) s.stamp_s = stamp_s;
    return s;
  } catch (const tf2::TransformException& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

RosSensorSource::RosSensorSource(const tf2_ros::Buffer& tf, const RosSourceConfig& config,
                                 const CameraIntrinsics& expected, ProblemLog& problems)
    : tf_(tf), config_(config), expected_(expected), problems_(problems) {
  validate(config_);
}

void RosSensorSource::refuse(const std::string& kind, const std::string& message) {
  ++counters_.frames_refused;
  problems_.report(kind, message + ": not planned on");
}

void RosSensorSource::on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& info) {
  info_ = info;
}

void RosSensorSource::on_depth_image(const sensor_msgs::Image::ConstPtr& image) {
  ++counters_.frames_in;
  if (!info_) {
    refuse("depth_image", "no camera_info received yet");
    return;
  }
  FrameConversion c = convert_depth_image(*image, *info_, expected_, config_.depth_unit_m);
  if (!c.frame) {
    refuse("depth_image", c.error);
    return;
  }
  accept(std::move(*c.frame), image->header.frame_id);
}

void RosSensorSource::on_point_cloud(const sensor_msgs::PointCloud2::ConstPtr& cloud) {
  ++counters_.frames_in;
  CloudConversion c = convert_point_cloud(*cloud);
  if (!c.frame) {
    refuse("point_cloud", c.error);
    return;
  }
  accept(std::move(*c.frame), cloud->header.frame_id);
}

void RosSensorSource::accept(robot::SensorFrame frame, const std::string& frame_id) {
  if (!config_.camera_frame.empty() && frame_id != config_.camera_frame) {
    refuse("camera_frame", "frame_id '" + frame_id + "' is not the camera frame '" +
                               config_.camera_frame + "' whose mount rb5 uses");
    return;
  }
  const double newest = waiting_ ? waiting_->stamp_s : last_stamp_s_;
  if (!(frame.stamp_s > newest)) {
    refuse("stamp", "frame stamp " + seconds(frame.stamp_s) + " s is not after the previous " +
                        seconds(newest) + " s (time went backwards?)");
    return;
  }
  if (waiting_) ++counters_.frames_replaced;
  waiting_ = std::move(frame);
}

std::optional<robot::PoseSample> RosSensorSource::resolve(double now_s) {
  if (!waiting_) return std::nullopt;
  const double stamp_s = waiting_->stamp_s;
  const double age_s = now_s - stamp_s;
  if (age_s > config_.frame_age_limit_s) {
    waiting_.reset();
    refuse("frame_age", "frame of " + seconds(stamp_s) + " s is " + seconds(age_s) + " s old at " +
                            seconds(now_s) + " s (limit " + seconds(config_.frame_age_limit_s) +
                            " s)");
    return std::nullopt;
  }
  std::string error;
  auto pose = lookup_pose(tf_, config_.map_frame, config_.base_frame, stamp_s, &error);
  if (!pose) {
    if (age_s >= config_.tf_wait_s) {
      waiting_.reset();
      refuse("tf", "no tf " + config_.map_frame + " -> " + config_.base_frame +
                       " at the frame's stamp " + seconds(stamp_s) + " s after waiting " +
                       seconds(age_s) + " s: " + error);
    }
    return std::nullopt;
  }
  if (!pose->pose_map.is_finite()) {
    waiting_.reset();
    refuse("tf", "tf " + config_.map_frame + " -> " + config_.base_frame + " is not finite at " +
                     seconds(stamp_s) + " s");
    return std::nullopt;
  }
  if (ready_) ++counters_.frames_replaced;
  ready_ = std::move(waiting_);
  waiting_.reset();
  last_stamp_s_ = stamp_s;
  return pose;
}

std::optional<robot::SensorFrame> RosSensorSource::poll(double now_s) {
  if (!ready_ || ready_->stamp_s > now_s) return std::nullopt;
  ++counters_.frames_accepted;
  std::optional<robot::SensorFrame> out = std::move(ready_);
  ready_.reset();
  return out;
}

RosPoseSource::RosPoseSource(const tf2_ros::Buffer& tf, const RosSourceConfig& config,
                             ProblemLog& problems)
    : tf_(tf), config_(config), problems_(problems), jump_(config.jump) {
  validate(config_);
}

void RosPoseSource::check_map_odom() {
  if (config_.odom_frame.empty()) return;
  try {
    const auto t = tf_.lookupTransform(config_.map_frame, config_.odom_frame, ros::Time(0));
    const double stamp_s = t.header.stamp.toSec();
    // A static map -> odom (stamp 0) never jumps; a published one is checked once per stamp.
    if (!(stamp_s > last_map_odom_stamp_s_) && stamp_s != 0.0) return;
    if (stamp_s == 0.0 && last_map_odom_stamp_s_ == 0.0) return;
    last_map_odom_stamp_s_ = stamp_s;
    if (auto jump = jump_.update(pose_from_transform(t.transform))) {
      if (!new_closure(stamp_s)) return;  // /rtabmap/info has told it
      problems_.report("loop_closure", describe(*jump) + " at " + seconds(stamp_s) +
                                           " s: a loop closure, the explorer re-anchors");
    }
  } catch (const tf2::TransformException&) {
    // No map -> odom (yet): RTAB-Map not running or no odom frame; nothing to detect.
  }
}

bool RosPoseSource::new_closure(double stamp_s) {
  const bool fresh = std::abs(stamp_s - last_closure_stamp_s_) > config_.closure_merge_s;
  last_closure_stamp_s_ = stamp_s;
  if (!fresh) return false;
  closure_pending_ = true;
  ++loop_closures_;
  return true;
}

void RosPoseSource::on_rtabmap_info(const RawMessage::ConstPtr& message) {
  const RtabmapInfoDecoding d = decode_rtabmap_info(message->type, message->definition,
                                                    {message->bytes.data(), message->bytes.size()});
  if (!d.info) {
    problems_.report("rtabmap_info", "/rtabmap/info: " + d.error + ": not used");
    return;
  }
  if (!d.info->loop_closure() || !new_closure(d.info->stamp_s)) return;
  problems_.report("loop_closure", "rtabmap/info: loop closure (loop closure id " +
                                       std::to_string(d.info->loop_closure_id) + ", proximity id " +
                                       std::to_string(d.info->proximity_id) + ") at " +
                                       seconds(d.info->stamp_s) + " s, the explorer re-anchors");
}

std::optional<robot::PoseSample> RosPoseSource::poll(double now_s) {
  check_map_odom();
  std::optional<robot::PoseSample> out;
  if (frame_pose_) {
    out = frame_pose_;
    frame_pose_.reset();
  } else {
    auto latest = lookup_pose(tf_, config_.map_frame, config_.base_frame, 0.0);
    if (!latest || !(latest->stamp_s > last_tf_stamp_s_) || latest->stamp_s > now_s) {
      return std::nullopt;
    }
    last_tf_stamp_s_ = latest->stamp_s;
    out = latest;
  }
  out->loop_closure = closure_pending_;
  closure_pending_ = false;
  return out;
}

}  // namespace rb5::ros1
