// Explorer::control() never drives on stale information (issue 9): frames that stop, poses that
// age or are not finite. The robot is a unicycle integrating the commands at 20 Hz in a straight
// corridor, planning at 2 Hz while frames come.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/config.hpp"
#include "config/config_yaml.hpp"
#include "explorer/explorer.hpp"
#include "synthetic_scan.hpp"

namespace rb5 {
namespace {

constexpr double kTick = 0.05;  // 20 Hz control

std::vector<test::Segment> corridor() {
  return {{{-2.0, 1.2}, {60.0, 1.2}}, {{-2.0, -1.2}, {60.0, -1.2}}, {{-2.0, -1.2}, {-2.0, 1.2}}};
}

struct Robot {
  Pose2 pose;
  double time_s = 0.0;
  double driven_m = 0.0;
  WheelCommand last;

  // One control tick at the pose of now, then the command integrated over the tick.
  void tick(Explorer& explorer) {
    last = explorer.control(pose, time_s);
    pose.x_m += last.linear_mps * std::cos(pose.yaw_rad) * kTick;
    pose.y_m += last.linear_mps * std::sin(pose.yaw_rad) * kTick;
    pose.yaw_rad = wrap_angle(pose.yaw_rad + last.angular_radps * kTick);
    driven_m += std::abs(last.linear_mps) * kTick;
    time_s += kTick;
  }
  // A planning step now, then ticks until the next one `period_s` later.
  void plan_and_drive(Explorer& explorer, double period_s) {
    explorer.update(test::make_scan(corridor(), pose), pose, time_s);
    const double next = time_s + period_s;
    while (time_s < next - 1e-9) tick(explorer);
  }
};

TEST(ExplorerStale, FramesStopThenTheRobotStopsWithinTheDocumentedDistance) {
  const Config config;
  const ExplorerConfig& e = config.explorer;
  Explorer explorer(config);
  Robot robot;
  // Frames at 0, 0.5, 1.0 and 1.5 s; control goes on at 20 Hz without frames for 40 s.
  for (int i = 0; i < 3; ++i) robot.plan_and_drive(explorer, e.planning_period_s);
  explorer.update(test::make_scan(corridor(), robot.pose), robot.pose, robot.time_s);
  const double last_frame_s = robot.time_s;
  robot.tick(explorer);
  ASSERT_GT(robot.last.linear_mps, 0.3) << "the robot must be driving when the frames stop";
  const double driven_at_last_frame = robot.driven_m - robot.last.linear_mps * kTick;
  const double limit_s = e.planning_period_s + e.frame_age_margin_s;
  double previous_mps = robot.last.linear_mps;
  while (robot.time_s < last_frame_s + 40.0) {
    robot.tick(explorer);
    // A ramp, not a jerk: per tick the speed falls by at most max speed * tick / margin.
    EXPECT_LE(previous_mps - robot.last.linear_mps,
              config.robot.max_speed_mps * kTick / e.frame_age_margin_s + 1e-9)
        << "at t " << robot.time_s;
    previous_mps = robot.last.linear_mps;
    // Stopped at the limit (times add up 0.05 s steps: the tick at the limit may be 1e-15 s
    // short of it), exactly zero beyond.
    const double age_s = robot.time_s - kTick - last_frame_s;
    if (age_s >= limit_s - 1e-9) {
      ASSERT_LT(std::abs(robot.last.linear_mps) + std::abs(robot.last.angular_radps), 1e-9)
          << "still moving at frame age " << age_s;
    }
    if (age_s >= limit_s + 1e-9) {
      ASSERT_EQ(robot.last, WheelCommand{}) << "at age " << age_s;
    }
  }
  // Documented bound (ExplorerConfig): max speed * (period + margin / 2) + one tick at the last
  // command (the old code drove on for 20 m).
  const double bound_m =
      config.robot.max_speed_mps * (e.planning_period_s + 0.5 * e.frame_age_margin_s + kTick);
  EXPECT_LE(robot.driven_m - driven_at_last_frame, bound_m);
  RecordProperty("driven_after_last_frame_m",
                 std::to_string(robot.driven_m - driven_at_last_frame));
  EXPECT_LT(explorer.last_control().freshness, 1e-12);
  EXPECT_EQ(explorer.state(), ExplorerState::kExploring);  // stopped, not stuck or recovering

  // Frames return: it drives again.
  robot.plan_and_drive(explorer, e.planning_period_s);
  EXPECT_GT(robot.last.linear_mps, 0.3);
  EXPECT_DOUBLE_EQ(explorer.last_control().freshness, 1.0);
}

TEST(ExplorerStale, NonFinitePoseOrTimeGivesZeroAndDrivingResumesAfter) {
  const Config config;
  Explorer explorer(config);
  Robot robot;
  robot.plan_and_drive(explorer, config.explorer.planning_period_s);
  explorer.update(test::make_scan(corridor(), robot.pose), robot.pose, robot.time_s);
  ASSERT_GT(explorer.control(robot.pose, robot.time_s).linear_mps, 0.3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Pose2 bad_poses[] = {{nan, 0.0, 0.0}, {0.0, inf, 0.0}, {0.0, 0.0, nan}};
  for (const Pose2& bad : bad_poses) {
    EXPECT_EQ(explorer.control(bad, robot.time_s + kTick), WheelCommand{});
    EXPECT_TRUE(explorer.last_control().invalid_input);
  }
  EXPECT_EQ(explorer.control(robot.pose, nan, robot.time_s + kTick), WheelCommand{});
  EXPECT_EQ(explorer.control(robot.pose, robot.time_s + kTick, nan), WheelCommand{});
  EXPECT_EQ(explorer.control(robot.pose, inf), WheelCommand{});
  // A good pose again: driving resumes (the NaN ticks changed no state).
  const WheelCommand resumed = explorer.control(robot.pose, robot.time_s + 2 * kTick);
  EXPECT_GT(resumed.linear_mps, 0.3);
  EXPECT_FALSE(explorer.last_control().invalid_input);
}

TEST(ExplorerStale, OldPoseSlowsAndStops) {
  const Config config;
  const double max_age = config.explorer.max_pose_age_s;
  Explorer explorer(config);
  Robot robot;
  robot.plan_and_drive(explorer, config.explorer.planning_period_s);
  explorer.update(test::make_scan(corridor(), robot.pose), robot.pose, robot.time_s);
  const double t = robot.time_s + kTick;
  const double fresh = explorer.control(robot.pose, t - 0.4 * max_age, t).linear_mps;
  ASSERT_GT(fresh, 0.3);
  EXPECT_DOUBLE_EQ(explorer.last_control().freshness, 1.0);
  // Three quarters of the limit: half way down the ramp.
  const double slowed =
      explorer.control(robot.pose, t + kTick - 0.75 * max_age, t + kTick).linear_mps;
  EXPECT_NEAR(explorer.last_control().freshness, 0.5, 1e-9);
  EXPECT_GT(slowed, 0.0);
  EXPECT_LT(slowed, fresh);
  EXPECT_EQ(explorer.control(robot.pose, t - max_age, t + 2 * kTick), WheelCommand{});
  EXPECT_EQ(explorer.control(robot.pose, t - 10.0, t + 3 * kTick), WheelCommand{});
  EXPECT_NEAR(explorer.last_control().pose_age_s, 10.0 + 3 * kTick, 1e-9);
  // Stamped well in the future: the clocks disagree, as bad as too old.
  EXPECT_EQ(explorer.control(robot.pose, t + 10.0, t + 4 * kTick), WheelCommand{});
  // A fresh pose again.
  EXPECT_GT(explorer.control(robot.pose, t + 5 * kTick, t + 5 * kTick).linear_mps, 0.3);
}

TEST(ExplorerStale, LimitsAreValidatedConfigKeys) {
  const Config defaults = load_config_yaml_string("");
  EXPECT_DOUBLE_EQ(defaults.explorer.planning_period_s, 0.5);
  EXPECT_DOUBLE_EQ(defaults.explorer.frame_age_margin_s, 0.5);
  const Config set = load_config_yaml_string("explorer: {frame_age_margin_s: 0.3}");
  EXPECT_DOUBLE_EQ(set.explorer.frame_age_margin_s, 0.3);
  const char* bad[][2] = {{"explorer: {frame_age_margin_s: 0}", "explorer.frame_age_margin_s"},
                          {"explorer: {frame_age_margin_s: .nan}", "explorer.frame_age_margin_s"},
                          {"explorer: {planning_period_s: -1}", "explorer.planning_period_s"},
                          {"explorer: {max_pose_age_s: 100}", "explorer.max_pose_age_s"}};
  for (const auto& [yaml, key] : bad) {
    try {
      load_config_yaml_string(yaml);
      ADD_FAILURE() << yaml << " was accepted";
    } catch (const ConfigError& err) {
      EXPECT_EQ(err.key(), key) << err.what();
    }
  }
  Config direct;
  direct.explorer.max_pose_age_s = 0.0;
  EXPECT_THROW(Explorer{direct}, ConfigError);  // the explorer validates through the same place
}

}  // namespace
}  // namespace rb5
