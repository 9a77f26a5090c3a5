// A small closed loop around RobotRuntime for its tests: a unicycle driven by the commands the
// runtime sends to a fake motor output, a camera rendering a straight corridor (map x, walls at
// y = +-1.2 m) around that pose, and a pose source reporting it. Time is simulated (10 ms steps).
// The corridor is rendered axis-aligned in base_link (the robot's yaw is ignored for the walls):
// good enough for a robot driving along it, which is all these tests need.
#pragma once
#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

#include "config/config.hpp"
#include "perception/synthetic_scene.hpp"
#include "radio/frame_transport.hpp"
#include "robot/event_log.hpp"
#include "robot/motor_output.hpp"
#include "robot/robot_runtime.hpp"
#include "robot/sensor_source.hpp"

namespace rb5::robot::test {

struct FakeMotors : MotorOutput {
  WheelCommand current;
  int commands = 0;
  int stops = 0;
  int commands_after_stop_on_shutdown = 0;
  bool shut = false;
  void command(const WheelCommand& c) override {
    current = c;
    ++commands;
    if (shut) ++commands_after_stop_on_shutdown;
  }
  void stop() override {
    current = {};
    ++stops;
  }
  void service(std::chrono::milliseconds) override {}
  bool link_up() const override { return true; }
  double battery_v() const override { return 14.8; }
};

struct CorridorWorld {
  Pose2 pose;
  double time_s = 0.0;
  double frame_period_s = 0.2;
  bool camera_on = true;
  bool camera_blind = false;
  bool pose_nan = false;
  Config config = half_resolution();

  // A 320 x 240 depth stream (same field of view): keeps each test well under a second.
  static Config half_resolution() {
    Config c;
    c.camera.intrinsics = {320, 240, 168.45, 216.45, 159.5, 119.5};
    return c;
  }

  std::vector<std::uint16_t> render() const {
    SyntheticScene scene;
    const double px = pose.x_m, py = pose.y_m;
    scene.boxes.push_back({{-2.0 - px, 1.2 - py, 0.0}, {60.0 - px, 1.3 - py, 1.0}});
    scene.boxes.push_back({{-2.0 - px, -1.3 - py, 0.0}, {60.0 - px, -1.2 - py, 1.0}});
    std::vector<std::uint16_t> depth;
    render_depth(scene, config.camera, depth);
    if (camera_blind) std::fill(depth.begin(), depth.end(), std::uint16_t{0});
    return depth;
  }
  void integrate(const WheelCommand& c, double dt_s) {
    pose.x_m += c.linear_mps * std::cos(pose.yaw_rad) * dt_s;
    pose.y_m += c.linear_mps * std::sin(pose.yaw_rad) * dt_s;
    pose.yaw_rad = wrap_angle(pose.yaw_rad + c.angular_radps * dt_s);
    time_s += dt_s;
  }
};

struct WorldCamera : SensorSource {
  CorridorWorld& world;
  double next_s = 0.0;
  explicit WorldCamera(CorridorWorld& w) : world(w) {}
  std::optional<SensorFrame> poll(double now_s) override {
    if (!world.camera_on || now_s < next_s) return std::nullopt;
    next_s = now_s + world.frame_period_s;
    SensorFrame f;
    f.stamp_s = now_s;
    f.image.depth = world.render();
    f.image.width_px = world.config.camera.intrinsics.width_px;
    f.image.height_px = world.config.camera.intrinsics.height_px;
    f.depth_scale_m = world.config.camera.depth_scale_m;
    f.intrinsics = world.config.camera.intrinsics;
    return f;
  }
};

struct WorldPose : PoseSource {
  CorridorWorld& world;
  bool jump_next = false;
  explicit WorldPose(CorridorWorld& w) : world(w) {}
  std::optional<PoseSample> poll(double now_s) override {
    PoseSample s{world.pose, now_s, jump_next};
    jump_next = false;
    if (world.pose_nan) s.pose_map.x_m = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
};

/// The runtime's world, camera, pose, motors and event log, stepped together in 10 ms steps.
struct ClosedLoop {
  static constexpr double kStep = 0.01;  ///< loop iteration [s]
  CorridorWorld world;
  WorldCamera camera{world};
  WorldPose pose{world};
  FakeMotors motors;
  std::ostringstream log_text;
  EventLog log{&log_text};
  double max_abs_speed = 0.0;

  /// Steps to `until_s`; `each` runs after every step (a test's base station or person).
  void run(RobotRuntime& runtime, double until_s, const std::function<void()>& each = {}) {
    while (world.time_s < until_s - 1e-9) {
      runtime.step(world.time_s);
      if (each) each();
      max_abs_speed = std::max(max_abs_speed, std::abs(motors.current.linear_mps));
      world.integrate(motors.current, kStep);
    }
  }
};

/// Two in-memory radios joined back to back (no loss): what one sends the other receives.
struct MemoryRadio : radio::FrameTransport {
  std::deque<std::vector<std::uint8_t>>* inbox = nullptr;
  std::deque<std::vector<std::uint8_t>>* outbox = nullptr;
  bool send(std::span<const std::uint8_t> frame) override {
    outbox->emplace_back(frame.begin(), frame.end());
    return true;
  }
  std::optional<radio::ReceivedFrame> receive(std::chrono::milliseconds) override {
    if (inbox->empty()) return std::nullopt;
    radio::ReceivedFrame f{std::move(inbox->front()), -60, 8};
    inbox->pop_front();
    return f;
  }
};

struct MemoryRadioPair {
  std::deque<std::vector<std::uint8_t>> to_robot, to_base;
  MemoryRadio robot, base;
  MemoryRadioPair() {
    robot.inbox = &to_robot;
    robot.outbox = &to_base;
    base.inbox = &to_base;
    base.outbox = &to_robot;
  }
};

}  // namespace rb5::robot::test
