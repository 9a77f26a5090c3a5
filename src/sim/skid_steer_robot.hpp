// The simulated RB5 body: skid-steer (differential-drive-like) kinematics of base_link in the
// `map` frame with speed, turn-rate and acceleration limits, wheel slip, and collisions of the
// real footprint (RobotConfig length x width) against cells taller than the clearance. A
// collision stops the robot where it was (it does not pass through) and is counted once per
// contact (a contact ends when the robot has moved 5 cm or turned 0.1 rad away from it).
#pragma once

#include <cstdint>
#include <random>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "sim/collision_map.hpp"

namespace rb5::sim {

struct SlipConfig {
  /// Skid steering turns less than commanded: achieved yaw rate = (1 - turn_slip) * command,
  /// with turn_slip drawn per second around this mean [-].
  double turn_slip_mean = 0.12;
  double turn_slip_jitter = 0.05;  ///< uniform +- around the mean [-]
  double linear_slip = 0.03;       ///< forward speed lost to wheel slip [-]
  /// Random lateral creep while turning [m/s per rad/s].
  double lateral_creep_m_per_rad = 0.01;
};

class SkidSteerRobot {
 public:
  SkidSteerRobot(const CollisionMap& collision, const RobotConfig& robot, const SlipConfig& slip,
                 const Pose2& start_map, std::uint64_t seed);

  struct StepResult {
    double distance_m = 0.0;     ///< path length travelled in this step
    bool collided = false;       ///< the motion was blocked by an obstacle
    bool new_collision = false;  ///< a new contact (counted)
  };
  /// Advances dt_s [s] under `command` (the body velocity asked for; limits and slip apply).
  StepResult step(const WheelCommand& command, double dt_s);

  const Pose2& pose_map() const { return pose_map_; }  ///< true pose
  double linear_mps() const { return linear_mps_; }
  double angular_radps() const { return angular_radps_; }
  int collisions() const { return collisions_; }
  bool in_contact() const { return in_contact_; }

 private:
  const CollisionMap& collision_;
  RobotConfig robot_;
  SlipConfig slip_;
  Pose2 pose_map_;
  double linear_mps_ = 0.0;
  double angular_radps_ = 0.0;
  double turn_slip_ = 0.0;
  double slip_timer_s_ = 0.0;
  int collisions_ = 0;
  bool in_contact_ = false;
  Pose2 contact_pose_map_;
  std::mt19937_64 rng_;
};

}  // namespace rb5::sim
