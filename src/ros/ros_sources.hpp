// The robot runtime's sensor and pose seams (src/robot/sensor_source.hpp) fed from ROS: depth
// images + camera_info or point clouds from the RealSense driver, the pose from tf map ->
// base_link (RTAB-Map), loop closures from jumps of map -> odom. Callbacks run on the node's
// thread (ros::spinOnce / callAvailable), the same thread that steps the runtime: no locks.
//
// A frame is planned on only when it converts cleanly, its stamp is after the previous frame's,
// it is at most `frame_age_limit_s` old, and tf has map -> base_link at its stamp (waiting up to
// `tf_wait_s` for it); the runtime then plans with the pose at the frame's stamp, so the
// decisions depend only on the messages (a rosbag replay gives the same plans).
#pragma once
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include <optional>
#include <string>

#include "robot/sensor_source.hpp"
#include "ros/map_odom_jump.hpp"
#include "ros/problem_log.hpp"
#include "ros/raw_message.hpp"

namespace rb5::ros1 {

struct RosSourceConfig {
  std::string map_frame = "map";
  std::string odom_frame = "odom";  ///< "" = no loop-closure detection from tf
  std::string base_frame = "base_link";
  /// The camera's optical frame the frames must come in when the mount is taken from tf
  /// ("" = any frame_id; the config's extrinsics are used).
  std::string camera_frame;
  double frame_age_limit_s = 0.5;  ///< older frames are not planned on [s; 0.01 .. 10]
  double tf_wait_s = 0.2;          ///< how long a frame waits for its tf [s; 0 .. 5]
  double depth_unit_m = 0.001;     ///< 16-bit depth unit [m]
  MapOdomJumpConfig jump;
  /// A loop closure from /rtabmap/info and a map -> odom jump less than this apart (ROS time) are
  /// one correction: told to the explorer and counted once [s; 0 .. 10].
  double closure_merge_s = 1.0;
};
/// Throws std::invalid_argument naming the parameter out of range.
void validate(const RosSourceConfig& config);

struct SourceCounters {
  std::size_t frames_in = 0;
  std::size_t frames_accepted = 0;  ///< delivered to the runtime
  std::size_t frames_refused = 0;   ///< bad message, old, backwards, no tf
  std::size_t frames_replaced = 0;  ///< a newer frame came before this one was delivered
  std::size_t poses = 0;
  std::size_t loop_closures = 0;
};

class RosSensorSource : public robot::SensorSource {
 public:
  RosSensorSource(const tf2_ros::Buffer& tf, const RosSourceConfig& config,
                  const CameraIntrinsics& expected, ProblemLog& problems);

  void on_camera_info(const sensor_msgs::CameraInfo::ConstPtr& info);
  void on_depth_image(const sensor_msgs::Image::ConstPtr& image);
  void on_point_cloud(const sensor_msgs::PointCloud2::ConstPtr& cloud);

  /// Checks the waiting frame at `now_s` (age, tf at its stamp). When it becomes ready, returns
  /// the pose of base_link in map at its stamp (give it to RosPoseSource::push_frame_pose()).
  std::optional<robot::PoseSample> resolve(double now_s);
  std::optional<robot::SensorFrame> poll(double now_s) override;

  const SourceCounters& counters() const { return counters_; }
  const RosSourceConfig& config() const { return config_; }
  /// The newest stamp delivered (-inf before the first) [s].
  double last_stamp_s() const { return last_stamp_s_; }

 private:
  void accept(robot::SensorFrame frame, const std::string& frame_id);
  void refuse(const std::string& kind, const std::string& message);

  const tf2_ros::Buffer& tf_;
  RosSourceConfig config_;
  CameraIntrinsics expected_;
  ProblemLog& problems_;
  sensor_msgs::CameraInfo::ConstPtr info_;
  std::optional<robot::SensorFrame> waiting_;  ///< converted, waiting for tf
  std::optional<robot::SensorFrame> ready_;
  double last_stamp_s_ = -1e300;
  SourceCounters counters_;
};

class RosPoseSource : public robot::PoseSource {
 public:
  RosPoseSource(const tf2_ros::Buffer& tf, const RosSourceConfig& config, ProblemLog& problems);

  /// The pose at a frame's stamp: returned by the next poll(), before newer tf poses.
  void push_frame_pose(const robot::PoseSample& sample) { frame_pose_ = sample; }
  std::optional<robot::PoseSample> poll(double now_s) override;

  /// RTAB-Map's Info (rtabmap_ros/Info or rtabmap_msgs/Info, kept serialized): a loop closure or
  /// proximity detection in it is a loop closure; an undecodable one is reported, not used.
  void on_rtabmap_info(const RawMessage::ConstPtr& info);

  std::size_t loop_closures() const { return loop_closures_; }

 private:
  void check_map_odom();
  /// True when this correction at `stamp_s` is a new one (not within closure_merge_s of the last).
  bool new_closure(double stamp_s);

  const tf2_ros::Buffer& tf_;
  RosSourceConfig config_;
  ProblemLog& problems_;
  MapOdomJumpDetector jump_;
  std::optional<robot::PoseSample> frame_pose_;
  double last_tf_stamp_s_ = -1e300;
  double last_map_odom_stamp_s_ = -1e300;
  bool closure_pending_ = false;
  double last_closure_stamp_s_ = -1e300;
  std::size_t loop_closures_ = 0;
};

/// base_link in map at `stamp_s` (0 = the latest), or nothing when tf cannot say.
std::optional<robot::PoseSample> lookup_pose(const tf2_ros::Buffer& tf,
                                             const std::string& map_frame,
                                             const std::string& base_frame, double stamp_s,
                                             std::string* error = nullptr);

}  // namespace rb5::ros1
