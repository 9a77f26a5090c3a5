// Tracking controller: from the guiding vector field to a wheel command, once per control tick.
//
// Desired heading = the direction of varphi, integrated as in Algorithm 1 Line 14
// (varphi_t = varphi_{t-1} + theta Delta phi(p_t), normalised). Turn rate = feed-forward (the
// field's rotation rate along the motion, Garcia de Marina et al. 2017) + heading_gain * heading
// error, saturated to the robot's turn rate. Speed = cruise speed reduced linearly with the
// heading error and with the obstacle distance ahead (zero under stop_distance_m), then shared
// with turning under the skid-steer limit |v| + |w| track / 2 <= max speed.
#pragma once

#include <limits>

#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "control/control_config.hpp"
#include "path/path_function.hpp"

namespace rb5 {

/// Checks a control configuration; throws std::invalid_argument naming the bad field.
void validate(const ControlConfig& config);

struct PathControllerInput {
  Pose2 pose_map;      ///< base_link in map now
  double dt_s = 0.05;  ///< time since the previous tick [s] (Line 14's step)
  /// Free distance ahead of the robot's front along its heading [m]; +inf when nothing seen.
  double obstacle_ahead_m = std::numeric_limits<double>::infinity();
};

struct PathControllerOutput {
  WheelCommand command;
  Vec2 field_map = Vec2::Zero();   ///< unit Delta phi(p) of Eq. 4 at the pose
  Vec2 varphi_map = Vec2::Zero();  ///< Line 14's integrated command direction (unit)
  double phi_value = 0.0;          ///< phi(p) at the pose (about the distance to the path) [m]
  double heading_error_rad = 0.0;  ///< desired minus actual heading, wrapped
};

class PathController {
 public:
  /// Throws std::invalid_argument on a bad configuration.
  PathController(const RobotConfig& robot, const ControlConfig& config);

  /// A new phi to track: picks s (direction of travel = `heading_map`) and k_e (by curvature).
  void set_path(const PathFunction& phi, const Vec2& p_map, const Vec2& heading_map);
  /// Same with s and k_e given.
  void set_path(const PathFunction& phi, double direction_sign, double k_e);

  /// One control tick. Throws std::invalid_argument on a non-finite pose.
  const PathControllerOutput& update(const PathControllerInput& input);

  bool has_path() const { return has_path_; }
  const PathFunction& path() const { return phi_; }
  double direction_sign() const { return direction_sign_; }
  double k_e() const { return k_e_; }
  /// k_e for a path of this maximum curvature (the SPEC's three values).
  double k_e_for_curvature(double curvature_per_m) const;
  const ControlConfig& config() const { return config_; }

 private:
  RobotConfig robot_;
  ControlConfig config_;
  PathFunction phi_;
  double direction_sign_ = 1.0;
  double k_e_ = 0.1;
  bool has_path_ = false;
  Vec2 varphi_map_ = Vec2::Zero();
  PathControllerOutput output_;
};

/// Skid-steer saturation: |w| <= max turn rate, then |v| <= max speed - |w| track / 2.
WheelCommand saturate_skid_steer(const WheelCommand& command, const RobotConfig& robot,
                                 double track_width_m);

}  // namespace rb5
