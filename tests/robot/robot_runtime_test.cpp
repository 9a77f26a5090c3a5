// RobotRuntime in a closed loop (runtime_harness.hpp): who drives, stale sensors, help
// requests, the radio's take-over and the shutdown order.
#include "robot/robot_runtime.hpp"

#include <gtest/gtest.h>
#include <malloc.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>
#include <vector>

#include "radio/base_link.hpp"
#include "robot/allocator_settings.hpp"
#include "runtime_harness.hpp"

namespace rb5::robot {
namespace {

using Loop = test::ClosedLoop;

TEST(RobotRuntime, WithoutRadioAutonomyExploresTheCorridor) {
  Loop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  loop.run(runtime, 10.0);
  EXPECT_EQ(runtime.driver(), Driver::kAutonomy);
  EXPECT_GT(loop.world.pose.x_m, 2.0) << "the explorer's commands must reach the motors";
  EXPECT_LT(std::abs(loop.world.pose.y_m), 1.0) << "still inside the corridor";
  // 20 Hz control over 10 s; planning as frames arrive, at most every planning_period_s.
  EXPECT_NEAR(static_cast<double>(runtime.counters().control_ticks), 200.0, 2.0);
  EXPECT_GE(runtime.counters().planning_steps, 17u);
  EXPECT_LE(runtime.counters().planning_steps, 21u);
  EXPECT_LE(loop.max_abs_speed, loop.world.config.robot.max_speed_mps + 1e-9);
}

// A simulation runs the planning thread in lock-step: no control tick may find a job running
// (it raced the job's start before, so the same run could drive differently, and a fault test
// measured from a tick that was not the fault's). Each update() sleeps 2 ms of wall time to
// widen the window (with the wait after step(), as before, the ticks did see the jobs).
TEST(RobotRuntime, LockStepPlanningNeverRacesTheControlTickAndRepeatsExactly) {
  std::vector<double> end_x;
  for (int run = 0; run < 2; ++run) {
    Loop loop;
    RuntimeOptions options;
    options.planning_thread = true;
    RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log, options);
    runtime.set_lockstep_planning(true);
    runtime.set_before_update([] { std::this_thread::sleep_for(std::chrono::milliseconds(2)); });
    loop.run(runtime, 5.0);
    EXPECT_EQ(runtime.counters().ticks_while_planning, 0u);
    EXPECT_GE(runtime.counters().planning_steps, 8u);
    end_x.push_back(loop.world.pose.x_m);
  }
  ASSERT_EQ(end_x.size(), 2u);
  EXPECT_EQ(end_x[0], end_x[1]) << "a lock-step run must repeat exactly";
}

TEST(RobotRuntime, CameraStopsThenTheRobotStopsWithinOneTickOfTheFrameAgeLimitAndResumes) {
  Loop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  loop.run(runtime, 8.0);
  ASSERT_GT(loop.motors.current.linear_mps, 0.1) << "driving when the camera stops";
  loop.world.camera_on = false;
  const double last_frame_s = loop.camera.next_s - loop.world.frame_period_s;
  double stopped_at_s = -1.0;
  loop.run(runtime, 14.0, [&] {
    const bool moving =
        loop.motors.current.linear_mps != 0.0 || loop.motors.current.angular_radps != 0.0;
    if (moving) stopped_at_s = -1.0;
    if (!moving && stopped_at_s < 0.0) stopped_at_s = loop.world.time_s;
  });
  const auto& e = loop.world.config.explorer;
  const double limit_s = e.planning_period_s + e.frame_age_margin_s;
  ASSERT_GT(stopped_at_s, 0.0) << "the robot never stopped without frames";
  RecordProperty("stopped_after_last_frame_s", std::to_string(stopped_at_s - last_frame_s));
  std::printf("stopped %.3f s after the last frame (limit %.3f s + one tick)\n",
              stopped_at_s - last_frame_s, limit_s);
  EXPECT_LE(stopped_at_s - last_frame_s, limit_s + 0.05 + 1e-9)
      << "stopped " << stopped_at_s - last_frame_s << " s after the last frame";
  const double x_stopped = loop.world.pose.x_m;
  loop.world.camera_on = true;
  loop.camera.next_s = 0.0;
  loop.run(runtime, 20.0);
  EXPECT_GT(loop.world.pose.x_m, x_stopped + 1.0) << "resumes when frames return";
}

// Standing while the explorer says it explores (here: the camera stopped, every command zero)
// for standing_help_after_s makes one help request, logged with its reason; moving again
// re-arms it. Without the option (0) nothing is asked.
TEST(RobotRuntime, StandingWhileExploringAsksForHelpOnceAfterTheLimit) {
  for (const double after_s : {5.0, 0.0}) {
    Loop loop;
    RuntimeOptions options;
    options.standing_help_after_s = after_s;
    RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log, options);
    loop.run(runtime, 8.0);
    ASSERT_GT(loop.motors.current.linear_mps, 0.1) << "driving when the camera stops";
    loop.world.camera_on = false;
    const double stop_s = loop.world.time_s;
    double asked_s = -1.0;
    loop.run(runtime, stop_s + 12.0, [&] {
      if (asked_s < 0.0 && runtime.counters().standing_help_requests > 0)
        asked_s = loop.world.time_s;
    });
    const auto& state = runtime.explorer_status().state;
    ASSERT_TRUE(state == ExplorerState::kExploring || state == ExplorerState::kTravelling ||
                state == ExplorerState::kRecovering)
        << to_string(state);
    if (after_s == 0.0) {
      EXPECT_EQ(runtime.counters().standing_help_requests, 0u);
      continue;
    }
    // Standing from about 1 s after the last frame (the frame age limit), asked 5 s later.
    ASSERT_GT(asked_s, 0.0) << "no help request after standing 11 s";
    std::printf("standing help: asked %.2f s after the camera stopped (limit %.1f s)\n",
                asked_s - stop_s, after_s);
    EXPECT_GT(asked_s - stop_s, after_s);
    EXPECT_LT(asked_s - stop_s, after_s + 1.5);
    EXPECT_EQ(runtime.counters().standing_help_requests, 1u) << "asked once per stand";
    EXPECT_NE(loop.log_text.str().find("\"reason\":\"standing\""), std::string::npos);
    loop.world.camera_on = true;
    loop.camera.next_s = 0.0;
    loop.run(runtime, loop.world.time_s + 10.0);
    EXPECT_EQ(runtime.counters().standing_help_requests, 1u);
  }
}

TEST(RobotRuntime, NonFinitePoseNeverReachesTheMotorsAndLoopClosureIsPassedOn) {
  Loop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  loop.run(runtime, 5.0);
  loop.world.pose_nan = true;
  loop.run(runtime, 7.0, [&] {
    ASSERT_TRUE(std::isfinite(loop.motors.current.linear_mps));
    ASSERT_TRUE(std::isfinite(loop.motors.current.angular_radps));
  });
  EXPECT_EQ(loop.motors.current, WheelCommand{});
  EXPECT_GT(loop.log.count("fault"), 0u);
  loop.world.pose_nan = false;
  loop.pose.jump_next = true;
  loop.run(runtime, 12.0);
  EXPECT_EQ(runtime.counters().loop_closures, 1u);
  EXPECT_EQ(loop.log.count("loop_closure"), 1u);
  EXPECT_GT(loop.motors.current.linear_mps, 0.0) << "drives again on a finite pose";
}

TEST(RobotRuntime, BlindCameraMakesTheExplorerStuckAndAsksForHelp) {
  Loop loop;
  loop.world.config.explorer.blind_frames_to_stuck = 3;
  loop.world.camera_blind = true;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  loop.run(runtime, 4.0);
  EXPECT_EQ(runtime.explorer().state(), ExplorerState::kStuck);
  EXPECT_EQ(runtime.counters().help_requests, 1u);
  EXPECT_EQ(loop.log.count("help_request"), 1u);
  EXPECT_EQ(loop.motors.current, WheelCommand{});
  EXPECT_LT(loop.world.pose.x_m, 0.05);
}

TEST(RobotRuntime, ShutdownStopsTheMotorsFirstAndLogsValidJsonLines) {
  Loop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log);
  loop.run(runtime, 6.0);
  ASSERT_NE(loop.motors.current, WheelCommand{});
  const int stops_before = loop.motors.stops;
  runtime.shutdown(loop.world.time_s);
  loop.motors.shut = true;
  EXPECT_EQ(loop.motors.stops, stops_before + 1);
  EXPECT_EQ(loop.motors.current, WheelCommand{});
  runtime.step(loop.world.time_s + 0.1);  // a late call after shutdown does nothing
  EXPECT_EQ(loop.motors.commands_after_stop_on_shutdown, 0);
  std::istringstream lines(loop.log_text.str());
  std::string line;
  std::string last_event;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);  // throws on invalid JSON
    ASSERT_TRUE(j.contains("t_s") && j.contains("event")) << line;
    last_event = j["event"];
    ++n;
  }
  EXPECT_GE(n, 2);
  EXPECT_EQ(last_event, "shutdown");
}

TEST(RobotRuntime, BadOptionsAreRejectedByName) {
  Loop loop;
  RuntimeOptions options;
  options.control_period_s = 0.0;
  try {
    RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log, options);
    FAIL() << "accepted control_period_s = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control_period_s"), std::string::npos) << e.what();
  }
  options = RuntimeOptions{};
  options.standing_help_after_s = 0.5;  // [0, or 1 .. 600]
  try {
    RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log, options);
    FAIL() << "accepted standing_help_after_s = 0.5";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("standing_help_after_s"), std::string::npos) << e.what();
  }
}

TEST(RobotRuntime, AnMmapThresholdOutsideItsRangeIsRejectedByName) {
  Loop loop;
  for (const std::size_t bad : {std::size_t{100}, kMaxMmapThresholdBytes + 1}) {
    RuntimeOptions options;
    options.mmap_threshold_bytes = bad;
    try {
      RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log,
                           options);
      FAIL() << "accepted mmap_threshold_bytes = " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("mmap_threshold_bytes"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(set_mmap_threshold(100), std::invalid_argument);
  EXPECT_TRUE(set_mmap_threshold(0));  // the allocator as it is
}

// With the runtime's threshold, a large temporary freed goes back to the system, also after a
// first one (glibc's own threshold rises to the size of the first block freed, and every later
// block of that size stays in the heap, resident once freed: the soak's growth).
TEST(RobotRuntime, ItsMmapThresholdGivesLargeTemporariesBackToTheSystem) {
#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
  GTEST_SKIP() << "glibc's allocator only (a sanitizer has its own)";
#else
  Loop loop;
  RobotRuntime runtime(loop.world.config, loop.camera, loop.pose, loop.motors, loop.log,
                       RuntimeOptions{});
  constexpr std::size_t kBlock = std::size_t{4} << 20;  // a 4 MB grid
  const auto mapped = [] { return ::mallinfo2().hblkhd; };
  for (int round = 0; round < 2; ++round) {
    const std::size_t before = mapped();
    auto* block = static_cast<volatile char*>(std::malloc(kBlock));
    ASSERT_NE(block, nullptr);
    block[0] = 1;
    EXPECT_GE(mapped(), before + kBlock) << "round " << round << ": the block is not mapped";
    std::free(const_cast<char*>(block));
    EXPECT_LT(mapped(), before + kBlock) << "round " << round << ": not given back";
  }
#endif
}

// The radio decides who drives: boot in hold, autonomy when the base says so, manual joystick,
// e-stop latched (STOP every tick) until released, hand-back; a forged frame changes nothing.
class RuntimeWithRadio : public ::testing::Test {
 protected:
  static radio::Key128 key() {
    return {0x3c, 0x9a, 0x51, 0xe2, 0x07, 0xb8, 0x6d, 0xf4,
            0x20, 0x8e, 0xc7, 0x1b, 0x95, 0x4a, 0xd3, 0x66};
  }
  RuntimeWithRadio() {
    radio::RobotLinkConfig rc;
    rc.robot_id = 5;
    rc.telemetry_interval_s = 0.5;
    rc.security.join_interval_s = 0.2;
    link_ = std::make_unique<radio::RobotLink>(key(), rc);
    radio::BaseLinkConfig bc;
    bc.robot_id = 5;
    bc.timing = {0.05, 0.1};
    base_ = std::make_unique<radio::BaseLink>(key(), bc);
    runtime_ = std::make_unique<RobotRuntime>(loop_.world.config, loop_.camera, loop_.pose,
                                              loop_.motors, loop_.log, RuntimeOptions{},
                                              TeleopPorts{*link_, radios_.robot});
  }
  void base_step() {
    const double now = loop_.world.time_s;
    while (auto f = radios_.base.receive(std::chrono::milliseconds(0))) {
      auto in = base_->on_frame(f->bytes, now);
      if (in.reply) radios_.base.send(*in.reply);
    }
    if (auto out = base_->next_frame(now)) radios_.base.send(*out);
    for (const auto& h : base_->take_help_requests()) help_.push_back(h);
  }
  void run(double until_s) {
    loop_.run(*runtime_, until_s, [&] { base_step(); });
  }

  Loop loop_;
  test::MemoryRadioPair radios_;
  std::unique_ptr<radio::RobotLink> link_;
  std::unique_ptr<radio::BaseLink> base_;
  std::unique_ptr<RobotRuntime> runtime_;
  std::vector<radio::HelpRequest> help_;
};

TEST_F(RuntimeWithRadio, TheBaseStationDecidesWhoDrives) {
  run(2.0);
  ASSERT_TRUE(base_->has_session());
  EXPECT_EQ(runtime_->driver(), Driver::kHold) << "boot: hold until the base says autonomy";
  EXPECT_LT(std::abs(loop_.world.pose.x_m), 1e-9);

  base_->send_command(radio::ModeCommand{radio::TeleopMode::autonomous});
  run(8.0);
  EXPECT_EQ(runtime_->driver(), Driver::kAutonomy);
  EXPECT_GT(loop_.world.pose.x_m, 1.0);

  // Manual: the joystick's command (forward 40 % of max speed), not the explorer's.
  base_->send_command(radio::ModeCommand{radio::TeleopMode::manual});
  base_->set_joystick(radio::DriveCommand{0, 40});
  run(10.0);
  EXPECT_EQ(runtime_->driver(), Driver::kManual);
  EXPECT_EQ(runtime_->explorer().state(), ExplorerState::kManual);
  EXPECT_DOUBLE_EQ(loop_.motors.current.linear_mps, 0.4 * loop_.world.config.robot.max_speed_mps);
  EXPECT_DOUBLE_EQ(loop_.motors.current.angular_radps, 0.0);

  // E-stop: STOP at every tick, refuses autonomy until released.
  base_->set_joystick(std::nullopt);
  base_->send_command(radio::ModeCommand{radio::TeleopMode::emergency_stop});
  run(11.0);
  ASSERT_EQ(runtime_->driver(), Driver::kEstop);
  const int stops = loop_.motors.stops;
  base_->send_command(radio::ModeCommand{radio::TeleopMode::autonomous});
  run(12.0);
  EXPECT_EQ(runtime_->driver(), Driver::kEstop) << "latched";
  EXPECT_GE(loop_.motors.stops - stops, 19) << "STOP at every control tick while latched";
  EXPECT_EQ(loop_.motors.current, WheelCommand{});

  // Forged (sealed with the root key, not the session key): rejected, nothing changes.
  const auto rejected = runtime_->counters().radio_frames_rejected;
  radios_.base.send(radio::seal_frame(key(), 5, radio::Direction::uplink, 1000,
                                      radio::EstopRelease{}, link_->mic_bytes()));
  run(12.5);
  EXPECT_EQ(runtime_->counters().radio_frames_rejected, rejected + 1);
  EXPECT_EQ(runtime_->driver(), Driver::kEstop);

  // Release (hold), then hand back to autonomy: the explorer drives again.
  base_->send_command(radio::EstopRelease{});
  run(13.5);
  EXPECT_EQ(runtime_->driver(), Driver::kHold);
  base_->send_command(radio::HandBack{});
  const double x_before = loop_.world.pose.x_m;
  run(18.0);
  EXPECT_EQ(runtime_->driver(), Driver::kAutonomy);
  EXPECT_GT(loop_.world.pose.x_m, x_before + 0.5);
  EXPECT_GE(loop_.log.count("driver"), 5u);
}

TEST_F(RuntimeWithRadio, StuckSendsAHelpRequestOverTheLink) {
  loop_.world.config.explorer.blind_frames_to_stuck = 3;
  loop_.world.camera_blind = true;
  runtime_ = std::make_unique<RobotRuntime>(loop_.world.config, loop_.camera, loop_.pose,
                                            loop_.motors, loop_.log, RuntimeOptions{},
                                            TeleopPorts{*link_, radios_.robot});
  run(1.0);
  base_->send_command(radio::ModeCommand{radio::TeleopMode::autonomous});
  run(6.0);
  EXPECT_EQ(runtime_->explorer().state(), ExplorerState::kStuck);
  ASSERT_EQ(help_.size(), 1u) << "one help request reached the base station";
  EXPECT_EQ(help_[0].reason, radio::HelpReason::stuck);
}

}  // namespace
}  // namespace rb5::robot
