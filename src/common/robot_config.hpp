// The robot and its camera: the numbers every stage and the simulator share (SPEC "The robot").
#pragma once

#include "common/geometry.hpp"

namespace rb5 {

/// The RB5 rocker-bogie robot. Defaults from the paper and SPEC.
struct RobotConfig {
  double length_m = 0.991;     ///< bounding box along base_link x
  double width_m = 0.762;      ///< bounding box along base_link y
  double clearance_m = 0.19;   ///< obstacles lower than this are driven over
  double height_m = 1.2;       ///< top of the robot incl. mast; height band top = this + margin
  double max_speed_mps = 0.5;  ///< top forward speed
  double max_turn_rate_radps = 0.8;    ///< top yaw rate that skid steering achieves
  double max_accel_mps2 = 0.5;         ///< forward acceleration limit
  double max_turn_accel_radps2 = 1.6;  ///< yaw acceleration limit
  double half_width_m() const { return 0.5 * width_m; }
};

/// Pinhole intrinsics of a depth image (pixels). Distortion is assumed zero (the D435 depth
/// stream reports Brown-Conrady with all-zero coefficients).
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 336.9;  ///< 640 / (2 tan(87/2 deg))
  double fy_px = 432.9;  ///< 480 / (2 tan(58/2 deg))
  double cx_px = 319.5;
  double cy_px = 239.5;
};

/// Pose of the camera optical frame (z forward, x right, y down) in base_link, given as the
/// position of the optical centre and the pitch of the optical axis below the horizontal.
struct CameraExtrinsics {
  double x_m = 0.25;                         ///< ahead of the robot centre
  double y_m = 0.0;                          ///< left of the robot centre
  double z_m = 0.45;                         ///< above the ground
  double pitch_down_rad = deg_to_rad(13.0);  ///< optical axis tilted down (positive = down)
  double yaw_rad = 0.0;                      ///< optical axis turned left (positive = left)
};

/// The Intel RealSense D435 depth stream as rb5 uses it (SPEC defaults).
struct CameraConfig {
  CameraIntrinsics intrinsics;
  CameraExtrinsics extrinsics;
  double hfov_rad = deg_to_rad(87.0);
  double vfov_rad = deg_to_rad(58.0);
  double min_range_m = 0.3;      ///< closer returns come back as 0 (invalid)
  double max_range_m = 10.0;     ///< the sensor's own limit; perception applies its range limit
  double depth_scale_m = 0.001;  ///< metres per depth unit (uint16)
};

}  // namespace rb5
