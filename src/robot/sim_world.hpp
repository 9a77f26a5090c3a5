// The simulator as the robot's world for `rb5 robot --sim`: the D435-like depth camera (a
// SensorSource), the SLAM-drift pose (a PoseSource) and the skid-steer body, moved by the wheel
// motion the emulated motor board drives. It keeps the truth a real robot does not have (the
// true pose, the coverage of the reachable space, collisions) for metrics.json. Faults can be
// injected: the camera stops or sees nothing, the pose turns NaN or jumps.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "config/config.hpp"
#include "robot/sensor_source.hpp"
#include "sim/collision_map.hpp"
#include "sim/coverage_tracker.hpp"
#include "sim/depth_camera.hpp"
#include "sim/pose_source.hpp"
#include "sim/reachable_space.hpp"
#include "sim/skid_steer_robot.hpp"
#include "sim/world.hpp"

namespace rb5::robot {

struct SimWorldOptions {
  double frame_period_s = 0.5;  ///< camera frames delivered this often (the planning rate) [s]
  double physics_dt_s = 0.01;   ///< body integration step [s]
  sim::PoseMode pose_mode = sim::PoseMode::kSlam;
  sim::SlamDriftConfig slam;
  sim::DepthNoiseConfig depth;
  sim::SlipConfig slip;
  std::uint64_t seed = 1;
};

/// A collision of the true footprint.
struct SimCollision {
  double t_s = 0.0;
  Pose2 true_map;
  WheelCommand motion;
};

class SimWorld {
 public:
  /// `world` must outlive this. Throws std::invalid_argument on a bad configuration.
  SimWorld(const sim::World& world, const Config& core, SimWorldOptions options);

  /// Moves the body for `dt_s` under the wheels' motion (from the board).
  void advance(const WheelCommand& wheel_motion, double t_s, double dt_s);

  SensorSource& camera() { return camera_source_; }
  PoseSource& pose() { return pose_source_; }

  // Faults.
  void set_camera_stopped(bool stopped) { camera_stopped_ = stopped; }
  void set_camera_blind(bool blind) { camera_blind_ = blind; }
  /// The pose source delivers NaN until cleared.
  void set_pose_nan(bool nan) { pose_nan_ = nan; }
  /// The next pose jumps by `offset` (a loop closure, flagged), and stays offset.
  void jump_pose(const Vec2& offset_m);

  const Pose2& true_pose() const { return body_.pose_map(); }
  const Pose2& slam_pose() const { return slam_.estimate_map(); }
  double coverage() const { return coverage_.coverage(); }
  const std::vector<std::uint8_t>& seen() const { return coverage_.seen(); }
  int collisions() const { return body_.collisions(); }
  const std::vector<SimCollision>& collision_log() const { return collisions_; }
  double distance_m() const { return distance_m_; }
  int loop_closures() const { return slam_.loop_closures(); }
  double pose_error_m() const { return slam_.position_error_m(); }
  const sim::World& world() const { return world_; }
  const sim::CollisionMap& collision_map() const { return collision_; }
  const sim::ReachableSpace& reachable() const { return reachable_; }

 private:
  class Camera : public SensorSource {
   public:
    explicit Camera(SimWorld& w) : w_(w) {}
    std::optional<SensorFrame> poll(double now_s) override;

   private:
    SimWorld& w_;
  };
  class Slam : public PoseSource {
   public:
    explicit Slam(SimWorld& w) : w_(w) {}
    std::optional<PoseSample> poll(double now_s) override;

   private:
    SimWorld& w_;
  };

  const sim::World& world_;
  Config core_;
  SimWorldOptions options_;
  sim::CollisionMap collision_;
  sim::ReachableSpace reachable_;
  sim::CoverageTracker coverage_;
  sim::DepthCamera depth_camera_;
  sim::SkidSteerRobot body_;
  sim::PoseSource slam_;
  Camera camera_source_{*this};
  Slam pose_source_{*this};

  double next_frame_s_ = 0.0;
  double now_s_ = 0.0;
  bool camera_stopped_ = false;
  bool camera_blind_ = false;
  bool pose_nan_ = false;
  Vec2 pose_offset_m_ = Vec2::Zero();
  bool jump_pending_ = false;
  bool closure_pending_ = false;
  bool pose_fresh_ = true;
  double distance_m_ = 0.0;
  std::vector<SimCollision> collisions_;
};

}  // namespace rb5::robot
