// The robot's inputs as seams: a camera source and a SLAM pose source. The runtime polls them
// from its loop; an adapter (recorded files, the simulator, later ROS topics) fills them. No
// source knows about the explorer, and the runtime knows nothing about where the data comes from.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "io/depth_png.hpp"
#include "perception/sensor_frame.hpp"

namespace rb5::robot {

/// One camera frame, owned: a depth image (depth units + scale + intrinsics) or an xyz cloud in
/// the camera optical frame. `stamp_s` is the capture time on the runtime's clock.
struct SensorFrame {
  double stamp_s = 0.0;
  bool is_cloud = false;
  // Depth image (is_cloud false): the decoded image, its depth unit and intrinsics.
  io::DepthImage image;
  double depth_scale_m = 0.001;
  CameraIntrinsics intrinsics;
  // Point cloud (is_cloud true): interleaved xyz [m].
  std::vector<float> xyz;

  DepthImageView depth_view() const { return image.view(intrinsics, depth_scale_m); }
  PointCloudView cloud_view() const { return {xyz.data(), xyz.size() / 3, 3}; }
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /// The newest frame captured at or before `now_s` that was not returned yet (older unread
  /// frames are skipped: the explorer plans on the latest view), or nothing.
  virtual std::optional<SensorFrame> poll(double now_s) = 0;
};

/// One SLAM pose: base_link in map at `stamp_s`. `loop_closure`: SLAM corrected the map (the
/// pose may jump); the runtime tells the explorer to re-anchor.
struct PoseSample {
  Pose2 pose_map;
  double stamp_s = 0.0;
  bool loop_closure = false;
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// The newest pose at or before `now_s` not returned yet, or nothing (the runtime keeps the
  /// last one, and the explorer stops as it ages). A loop-closure notice on a skipped sample is
  /// carried to the returned one.
  virtual std::optional<PoseSample> poll(double now_s) = 0;
};

}  // namespace rb5::robot
