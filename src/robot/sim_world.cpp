#include "robot/sim_world.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/sim_setup.hpp"

namespace rb5::robot {

SimWorld::SimWorld(const sim::World& world, const Config& core, SimWorldOptions options)
    : world_(world),
      core_(core),
      options_(options),
      collision_(world.grid, core.robot),
      reachable_(sim::reachable_space_for(world, collision_, core)),
      coverage_(sim::coverage_tracker_for(world, reachable_, core)),
      // The same seeds as sim::Simulation: the same world noise for the same --seed.
      depth_camera_(core.camera, options.depth, sim::sim_seeds(options.seed).camera),
      body_(collision_, core.robot, options.slip, world.start_map,
            sim::sim_seeds(options.seed).body),
      slam_(options.pose_mode, options.slam, world.start_map, sim::sim_seeds(options.seed).pose) {
  if (!(options_.frame_period_s >= 0.01 && options_.frame_period_s <= 60.0)) {
    throw std::invalid_argument("sim world: frame_period_s must be in [0.01, 60] s");
  }
  if (!(options_.physics_dt_s > 0.0 && options_.physics_dt_s <= 0.05)) {
    throw std::invalid_argument("sim world: physics_dt_s must be in (0, 0.05] s");
  }
  depth_camera_.set_blocking_height(core.robot.clearance_m);
}

void SimWorld::advance(const WheelCommand& wheel_motion, double t_s, double dt_s) {
  const int substeps = std::max(1, static_cast<int>(std::lround(dt_s / options_.physics_dt_s)));
  const double dt = dt_s / substeps;
  for (int k = 0; k < substeps; ++k) {
    const sim::SkidSteerRobot::StepResult r = body_.step(wheel_motion, dt);
    distance_m_ += r.distance_m;
    if (r.new_collision) collisions_.push_back({t_s, body_.pose_map(), wheel_motion});
    slam_.update(body_.pose_map());
    if (slam_.jumped()) closure_pending_ = true;
  }
  now_s_ = t_s + dt_s;
  pose_fresh_ = true;
}

void SimWorld::jump_pose(const Vec2& offset_m) {
  pose_offset_m_ += offset_m;
  jump_pending_ = true;
  pose_fresh_ = true;
}

std::optional<SensorFrame> SimWorld::Camera::poll(double now_s) {
  if (now_s + 1e-9 < w_.next_frame_s_) return std::nullopt;
  w_.next_frame_s_ = now_s + w_.options_.frame_period_s;
  if (w_.camera_stopped_) return std::nullopt;
  // The frame of the true pose; the coverage truth counts what the camera saw.
  w_.depth_camera_.render(w_.world_.grid, w_.body_.pose_map());
  w_.coverage_.observe(w_.depth_camera_);
  SensorFrame frame;
  frame.stamp_s = now_s;
  frame.intrinsics = w_.core_.camera.intrinsics;
  frame.depth_scale_m = w_.core_.camera.depth_scale_m;
  frame.image.width_px = frame.intrinsics.width_px;
  frame.image.height_px = frame.intrinsics.height_px;
  if (w_.camera_blind_) {
    // No valid depth anywhere (a covered lens, a washed-out scene).
    frame.image.depth.assign(static_cast<std::size_t>(frame.image.width_px) *
                                 static_cast<std::size_t>(frame.image.height_px),
                             0);
  } else {
    frame.image.depth = w_.depth_camera_.buffer();
  }
  return frame;
}

std::optional<PoseSample> SimWorld::Slam::poll(double now_s) {
  if (!w_.pose_fresh_) return std::nullopt;
  w_.pose_fresh_ = false;
  PoseSample sample;
  sample.stamp_s = now_s;
  sample.pose_map = w_.slam_.estimate_map();
  sample.pose_map.x_m += w_.pose_offset_m_.x();
  sample.pose_map.y_m += w_.pose_offset_m_.y();
  sample.loop_closure = w_.closure_pending_ || w_.jump_pending_;
  w_.closure_pending_ = false;
  w_.jump_pending_ = false;
  if (w_.pose_nan_) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    sample.pose_map = {nan, nan, nan};
  }
  return sample;
}

}  // namespace rb5::robot
