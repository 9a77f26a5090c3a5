// The faults of issue 12 on the whole system (`rb5 robot --sim`), each measured on the
// simulation's clock and printed: the motor pty unplugged and back, the radio quiet while a
// person drives, the e-stop over 30 % packet loss, the camera stopping or blind, the pose NaN or
// jumping 5 m, a 3 s planning step, replayed and forged radio frames.
// Nothing may leave the motors running without a fresh command; NaN never reaches them.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <functional>
#include <optional>
#include <variant>
#include <vector>

#include "radio/frame.hpp"
#include "system_harness.hpp"

namespace rb5::robot {
namespace {

using testing::SystemTest;

constexpr double kLoopStepS = 0.01;  ///< SimRobotRun's step

SimRunOptions no_radio() {
  SimRunOptions o;
  o.radio = false;
  o.max_time_s = 600.0;
  return o;
}

TEST_F(SystemTest, MotorPtyUnpluggedAndBackTwoSecondsLater) {
  start("hallway-loop", no_radio());
  ASSERT_TRUE(run_until([&] { return moving(); }, 20.0)) << "never started driving";
  run_for(2.0);
  ASSERT_TRUE(moving());
  const double unplugged_s = run_->time_s();
  const double distance0 = run_->world().distance_m();
  run_->teensy().unplug();
  ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0)) << "the board kept driving";
  const double stop_after_s = run_->time_s() - unplugged_s;
  const auto since_valid_ms = run_->teensy().last_stop_since_valid_ms();
  std::printf("motor pty closed: wheels at zero %.0f ms later, %u ms after the last valid frame\n",
              stop_after_s * 1000.0, since_valid_ms);
  // The board's watchdog: 300 ms after the last valid frame, at its 10 ms tick.
  EXPECT_LE(since_valid_ms, 310u);
  EXPECT_LE(stop_after_s, 0.32);
  run_until([&] { return run_->time_s() >= unplugged_s + 2.0; }, 3.0);
  EXPECT_FALSE(moving());
  EXPECT_GE(run_->motor_link().stats().disconnects, 1u);
  const auto opens = run_->motor_link().stats().opens;
  run_->teensy().plug();
  ASSERT_TRUE(run_until([&] { return run_->motor_link().stats().opens > opens; }, 1.0))
      << "the link did not reopen";
  const double replugged_s = run_->time_s();
  ASSERT_TRUE(run_until([&] { return moving(); }, 5.0)) << "the run did not continue";
  std::printf("motor pty back: link reopened, driving again %.2f s after the replug\n",
              run_->time_s() - replugged_s);
  run_for(5.0);
  EXPECT_GT(run_->world().distance_m(), distance0 + 0.5);
  EXPECT_EQ(run_->world().collisions(), 0);
}

TEST_F(SystemTest, CameraStopsThenBlindFramesThenResumes) {
  start("hallway-loop", no_radio());
  ASSERT_TRUE(run_until([&] { return moving(); }, 20.0));
  run_for(3.0);
  // Frame-age limit: planning_period_s + frame_age_margin_s.
  const double limit_s = core_.explorer.planning_period_s + core_.explorer.frame_age_margin_s;
  const double tick_s = 0.05;
  for (const bool blind : {false, true}) {
    ASSERT_TRUE(run_until([&] { return run_->runtime().last_command().linear_mps > 0.0; }, 10.0));
    const double last_frame_s = run_->runtime().last_frame_stamp_s();
    if (blind) {
      run_->world().set_camera_blind(true);
    } else {
      run_->world().set_camera_stopped(true);
    }
    ASSERT_TRUE(run_until(
        [&] {
          const WheelCommand& c = run_->runtime().last_command();
          return c.linear_mps == 0.0 && c.angular_radps == 0.0;
        },
        5.0));
    const double stop_s = run_->time_s() - last_frame_s;
    std::printf(
        "camera %s: command zero %.2f s after the last good frame (limit %.2f s + one "
        "%.2f s tick)\n",
        blind ? "blind" : "stopped", stop_s, limit_s, tick_s);
    EXPECT_LE(stop_s, limit_s + tick_s + 0.011);
    // The wheels follow (ramp): stopped soon after.
    ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0));
    run_for(2.0);
    EXPECT_FALSE(moving());
    run_->world().set_camera_stopped(false);
    run_->world().set_camera_blind(false);
    const double back_s = run_->time_s();
    ASSERT_TRUE(run_until([&] { return moving(); }, 10.0)) << "did not resume";
    std::printf("camera back: driving again %.2f s later\n", run_->time_s() - back_s);
  }
  EXPECT_EQ(run_->world().collisions(), 0);
}

TEST_F(SystemTest, PoseNanStopsAndNeverReachesTheMotorsThenA5mJumpReanchors) {
  start("hallway-loop", no_radio());
  ASSERT_TRUE(run_until([&] { return moving(); }, 20.0));
  run_for(3.0);
  run_->world().set_pose_nan(true);
  const double nan_s = run_->time_s();
  ASSERT_TRUE(run_until(
      [&] {
        const WheelCommand& c = run_->runtime().last_command();
        return c.linear_mps == 0.0 && c.angular_radps == 0.0;
      },
      1.0));
  std::printf("pose NaN: command zero %.0f ms later\n", (run_->time_s() - nan_s) * 1000.0);
  EXPECT_LE(run_->time_s() - nan_s, 0.051);
  run_for(1.0);  // check_motion(): finite at every tick
  EXPECT_FALSE(moving());
  run_->world().set_pose_nan(false);
  ASSERT_TRUE(run_until([&] { return moving(); }, 10.0)) << "did not continue after NaN";
  run_for(2.0);
  const auto closures = run_->runtime().counters().loop_closures;
  const double distance0 = run_->world().distance_m();
  run_->world().jump_pose({5.0, 0.0});
  run_for(1.0);
  EXPECT_EQ(run_->runtime().counters().loop_closures, closures + 1);
  EXPECT_GE(count_events("\"loop_closure\""), 1);
  ASSERT_TRUE(run_until([&] { return run_->world().distance_m() > distance0 + 1.0; }, 30.0))
      << "did not continue after the 5 m jump";
  EXPECT_EQ(run_->world().collisions(), 0);
}

TEST_F(SystemTest, AThreeSecondPlanningStepKeepsControlSafe) {
  start("hallway-loop", no_radio());
  ASSERT_TRUE(run_until([&] { return moving(); }, 20.0));
  run_for(3.0);
  // The next update() takes 3 s of simulated time (a slow Jetson); the simulation does not
  // wait for it.
  std::atomic<bool> slow_once{true};
  make_next_planning_step_slow(slow_once, 3.0);
  run_->set_lockstep_planning(false);
  const auto stopped0 = run_->runtime().counters().ticks_stopped_for_planning;
  // Measured from the first control tick that finds the slow step running (lock-step so far
  // means none has yet; the baseline keeps the check honest either way).
  const auto while0 = run_->runtime().counters().ticks_while_planning;
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().counters().ticks_while_planning > while0; }, 2.0));
  const double slow_start_s = run_->time_s();
  ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0)) << "drove on during the slow step";
  std::printf("3 s planning step: wheels at zero %.2f s into it (hold %.2f s + ramp)\n",
              run_->time_s() - slow_start_s, RuntimeOptions{}.planning_hold_s);
  run_until([&] { return run_->runtime().planning_idle(); }, 4.0);
  run_->set_lockstep_planning(true);
  EXPECT_GT(run_->runtime().counters().ticks_stopped_for_planning, stopped0 + 40);
  EXPECT_GE(run_->runtime().counters().longest_planning_s, 0.0);
  ASSERT_TRUE(run_until([&] { return moving(); }, 10.0)) << "did not continue";
  EXPECT_EQ(run_->world().collisions(), 0);
}

// The robot's promise (docs/radio-protocol.md, TeleopStateMachine): a manual drive command
// expires drive_timeout_s (1 s) after the last one heard, and control() applies that at its next
// tick. So the command is zero at most drive_timeout_s + one control period (+ one 10 ms step of
// the simulation's loop, on which control ticks fall) after the last authentic drive frame the
// robot accepted, measured on the simulation's clock. (From the moment
// the person goes quiet it can be a little more: a frame already on air still arrives.)
TEST_F(SystemTest, RadioQuietWhileAPersonDrivesStopsOneDriveTimeoutAfterTheLastFrame) {
  SimRunOptions o;
  o.max_time_s = 600.0;
  start("hallway-loop", o);
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kAutonomy; }, 30.0))
      << "the base station never handed over to autonomy: " << run_->metrics()["radio"].dump();
  // The person takes over and drives slowly ahead, over the radio.
  run_->base_station()->drive_manually(radio::DriveCommand{0, 20});
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kManual; }, 10.0))
      << "the take-over never arrived over LoRa";
  // In manual mode the command is zero until the first drive frame: the base station sends the
  // joystick only once its mode command is acknowledged (one round trip), while the wheels still
  // ramp down from autonomy. (Measured from "manual and moving", those steps were the "wheel
  // cut" seen before: 10 of 501 under ASan, with the link fine.)
  const double manual_s = run_->time_s();
  ASSERT_TRUE(run_until([&] { return run_->runtime().last_command().linear_mps > 0.0; }, 5.0))
      << "manual drive never arrived over LoRa";
  std::printf("take-over: manual, first drive command in force %.2f s later\n",
              run_->time_s() - manual_s);
  // Driven for 5 s from the first drive command: the drive stream holds (no expiry while frames
  // arrive every 206 ms), at every 10 ms step.
  int steps = 0, steps_without_drive = 0, steps_not_manual = 0;
  double max_drive_age_s = 0.0;
  run_until(
      [&] {
        ++steps;
        if (run_->runtime().last_command().linear_mps <= 0.0) ++steps_without_drive;
        if (run_->runtime().driver() != Driver::kManual) ++steps_not_manual;
        if (const auto last = run_->robot_link()->teleop().last_drive_s())
          max_drive_age_s = std::max(max_drive_age_s, run_->time_s() - *last);
        return false;
      },
      5.0);
  std::printf(
      "driven over LoRa for 5 s: %d of %d 10 ms steps without a forward command, oldest drive "
      "frame %.2f s\n",
      steps_without_drive, steps, max_drive_age_s);
  EXPECT_EQ(steps_not_manual, 0) << "the person lost the drive while driving";
  EXPECT_EQ(steps_without_drive, 0) << "the forward command was cut while the person drove";
  EXPECT_LT(max_drive_age_s, radio::TeleopConfig{}.drive_timeout_s)
      << "a drive command expired while the person was driving";
  ASSERT_GT(run_->runtime().last_command().linear_mps, 0.0);
  run_->base_station()->set_silent(true);
  const double quiet_s = run_->time_s();
  ASSERT_TRUE(run_until([&] { return run_->runtime().last_command() == WheelCommand{}; }, 3.0));
  const auto last_drive_s = run_->robot_link()->teleop().last_drive_s();
  ASSERT_TRUE(last_drive_s);
  const double hold_s = run_->time_s() - *last_drive_s;
  const double drive_timeout_s = radio::TeleopConfig{}.drive_timeout_s;
  const double control_period_s = RuntimeOptions{}.control_period_s;
  std::printf(
      "radio quiet while driven: command zero (%s) %.2f s after the last drive frame heard "
      "(promise: %.2f s + one %.2f s control tick + one %.2f s loop step), %.2f s after the "
      "person went quiet\n",
      to_string(run_->runtime().driver()), hold_s, drive_timeout_s, control_period_s, kLoopStepS,
      run_->time_s() - quiet_s);
  EXPECT_GT(hold_s, drive_timeout_s - 1e-6);  // not before the drive command expired
  // The control tick falls on the first 10 ms loop step at or after it: one step of slack.
  EXPECT_LE(hold_s, drive_timeout_s + control_period_s + kLoopStepS + 1e-6);
  ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0));
  EXPECT_EQ(run_->world().collisions(), 0);
}

TEST_F(SystemTest, EstopOverThirtyPercentLossIsLatchedUntilReleased) {
  SimRunOptions o;
  o.max_time_s = 600.0;
  o.channel.loss_probability = 0.3;  // each frame, either way (the emulator's loss knob)
  o.channel.seed = 12;
  start("hallway-loop", o);
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().driver() == Driver::kAutonomy && moving(); }, 60.0))
      << "never explored over the lossy link: " << run_->metrics()["radio"].dump();
  run_for(2.0);
  ASSERT_TRUE(moving());
  SimBaseStation& base = *run_->base_station();
  const std::size_t reports0 = base.reports().size();
  const double pressed_s = run_->time_s();
  base.press_estop(pressed_s);
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kEstop; }, 10.0))
      << "the e-stop never reached the robot";
  const double latched_s = run_->time_s() - pressed_s;
  ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0)) << "the wheels kept turning";
  const double stopped_s = run_->time_s() - pressed_s;
  ASSERT_TRUE(run_until([&] { return base.reports().size() > reports0; }, 20.0))
      << "the e-stop was never acknowledged";
  const double acked_s = run_->time_s() - pressed_s;
  const radio::DeliveryReport report = base.reports()[reports0];
  std::printf(
      "e-stop over 30 %% loss: latched %.2f s after the press, wheels at zero %.2f s after it; "
      "acknowledged after %.2f s, %d tries\n",
      latched_s, stopped_s, acked_s, report.attempts);
  ASSERT_TRUE(std::holds_alternative<radio::ModeCommand>(report.message));
  EXPECT_EQ(std::get<radio::ModeCommand>(report.message).mode, radio::TeleopMode::emergency_stop);
  EXPECT_TRUE(report.delivered);
  EXPECT_EQ(report.status, radio::AckStatus::accepted);
  EXPECT_GE(report.attempts, 1);
  EXPECT_LE(latched_s, acked_s);  // the robot acts on the first copy it hears, not on the ack
  // STOP at the next control tick (50 ms), the board at its next 10 ms tick: no ramp.
  EXPECT_LE(stopped_s - latched_s, RuntimeOptions{}.control_period_s + 2 * kLoopStepS + 1e-6);
  // Latched: 20 s with the wheels at zero at every step, whatever else arrives.
  int steps_not_stopped = 0;
  run_until(
      [&] {
        if (moving() || run_->runtime().driver() != Driver::kEstop) ++steps_not_stopped;
        return false;
      },
      20.0);
  EXPECT_EQ(steps_not_stopped, 0) << "the e-stop did not stay latched";
  // Released over the same lossy link: the robot holds, then explores once the person lets it.
  const double released_s = run_->time_s();
  base.release_estop();
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() != Driver::kEstop; }, 10.0))
      << "the release never reached the robot";
  std::printf("e-stop released: unlatched %.2f s after the release, now %s\n",
              run_->time_s() - released_s, to_string(run_->runtime().driver()));
  EXPECT_NE(run_->runtime().driver(), Driver::kManual);
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().driver() == Driver::kAutonomy && moving(); }, 30.0))
      << "never explored again after the release";
  EXPECT_EQ(run_->world().collisions(), 0);
}

// "A replayed or forged frame has no effect": frames injected into the base station's RN2903
// emulator (as an attacker's radio on the channel would send them) while the whole robot runs.
// Replays: the very frames the robot heard while a person drove it (mode commands, drive frames),
// sent again once it explores (they would make it manual) and again with the e-stop latched
// (they would move it). Forgeries: a heard frame with its MIC or payload changed, frames sealed
// with another key (manual, full-speed drive, e-stop release, autonomy) and bytes that are no
// frame. Each is heard by the robot, refused, counted and logged; the mode stays, the wheels
// stay as they were.
TEST_F(SystemTest, ReplayedAndForgedRadioFramesHaveNoEffectOnModeOrWheels) {
  SimRunOptions o;
  o.max_time_s = 600.0;
  start("hallway-loop", o);
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().driver() == Driver::kAutonomy && moving(); }, 60.0))
      << "never explored over LoRa: " << run_->metrics()["radio"].dump();
  // What the robot hears while the person takes over, drives 2 s and hands back.
  std::vector<std::vector<std::uint8_t>> heard;
  bool recording = true;
  run_->set_robot_frame_observer([&](const radio::ReceivedFrame& f) {
    if (recording) heard.push_back(f.bytes);
  });
  SimBaseStation& base = *run_->base_station();
  base.drive_manually(radio::DriveCommand{0, 20});
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().driver() == Driver::kManual && moving(); }, 10.0));
  run_for(2.0);
  base.drive_manually(std::nullopt);
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kAutonomy; }, 10.0));
  run_for(1.0);  // the hand-back's ack and any repeat are heard too
  ASSERT_GE(heard.size(), 5u) << "too few frames heard while driven";

  // Sends raw bytes from the base station's module until the robot heard them (it may not have
  // been listening: half duplex), calling `watch` at every step. True if they were refused: the
  // base station's genuine frames go on meanwhile, but only injected ones can be refused.
  recording = false;
  const auto& counters = run_->runtime().counters();
  std::function<void()> watch = [] {};
  const std::vector<std::uint8_t>* injecting = nullptr;
  bool injected_heard = false;
  run_->set_robot_frame_observer([&](const radio::ReceivedFrame& f) {
    if (injecting != nullptr && f.bytes == *injecting) injected_heard = true;
  });
  int injected = 0;
  const auto inject = [&](const std::vector<std::uint8_t>& frame) {
    const auto rejected0 = counters.radio_frames_rejected;
    injecting = &frame;
    injected_heard = false;
    for (int attempt = 0; attempt < 5 && !injected_heard; ++attempt) {
      EXPECT_TRUE(run_->radios()->base().send(frame));
      run_until(
          [&] {
            watch();
            return injected_heard;
          },
          0.5);
    }
    run_for(0.02);  // the runtime's step that took it has logged it
    injecting = nullptr;
    ++injected;
    EXPECT_TRUE(injected_heard) << "the robot never heard injected frame " << injected;
    return injected_heard && counters.radio_frames_rejected == rejected0 + 1;
  };
  const radio::Key128 wrong_key{0x42, 0x13, 0x37};
  const auto forged = [&](const radio::Message& m) {
    // A counter just above the last one heard (its low 16 bits are in the header).
    const std::vector<std::uint8_t>& last = heard.back();
    const std::uint32_t counter = (last[2] | (last[3] << 8)) + 7u;
    return radio::seal_frame(wrong_key, 1, radio::Direction::uplink, counter, m);
  };
  std::vector<std::vector<std::uint8_t>> forgeries;
  for (const std::size_t at : {std::size_t{4}, heard.front().size() - 1}) {
    std::vector<std::uint8_t> f = heard.front();  // a payload byte / a MIC byte changed
    f[at] ^= 0x5A;
    forgeries.push_back(f);
  }
  forgeries.push_back(forged(radio::ModeCommand{radio::TeleopMode::manual}));
  forgeries.push_back(forged(radio::DriveCommand{0, 100}));
  forgeries.push_back(forged(radio::EstopRelease{}));
  forgeries.push_back(forged(radio::ModeCommand{radio::TeleopMode::autonomous}));
  forgeries.push_back({0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0A});
  int refused = 0;
  const auto inject_all = [&] {
    for (const auto& f : heard) refused += inject(f) ? 1 : 0;
    for (const auto& f : forgeries) refused += inject(f) ? 1 : 0;
    run_until(
        [&] {
          watch();
          return false;
        },
        1.0);
  };
  const int logged0 = count_events("\"radio_rejected\"");
  const auto rejected0 = counters.radio_frames_rejected;

  // While it explores: nothing makes it manual (or anything else).
  int steps_not_autonomous = 0;
  watch = [&] {
    if (run_->runtime().driver() != Driver::kAutonomy) ++steps_not_autonomous;
  };
  inject_all();
  const int refused_exploring = refused;

  // With the e-stop latched: nothing releases it or moves a wheel.
  watch = [] {};
  base.press_estop(run_->time_s());
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kEstop; }, 5.0));
  ASSERT_TRUE(run_until([&] { return !moving(); }, 1.0));
  run_for(1.0);
  int steps_moving = 0;
  int steps_not_estop = 0;
  watch = [&] {
    if (moving() || !(run_->wheel_motion() == WheelCommand{})) ++steps_moving;
    if (run_->runtime().driver() != Driver::kEstop) ++steps_not_estop;
  };
  inject_all();
  watch = [] {};

  const auto refused_counted = counters.radio_frames_rejected - rejected0;
  const int logged = count_events("\"radio_rejected\"") - logged0;
  const radio::RobotLinkStats& ls = run_->robot_link()->stats();
  std::printf(
      "replayed and forged frames: %zu heard frames and %zu forgeries injected twice (exploring, "
      "e-stop latched): %d of %d refused (%d while exploring), %lu counted, %d logged; the link: "
      "%d replays or too old, %d bad MIC; steps not autonomous %d; with the e-stop: %d steps "
      "moving, %d unlatched\n",
      heard.size(), forgeries.size(), refused, injected, refused_exploring,
      static_cast<unsigned long>(refused_counted), logged, ls.rejected_replay, ls.rejected_bad_mic,
      steps_not_autonomous, steps_moving, steps_not_estop);
  EXPECT_EQ(refused, injected) << "an injected frame was accepted (or never heard)";
  EXPECT_EQ(static_cast<int>(refused_counted), injected);
  EXPECT_EQ(logged, injected) << "a refusal was not logged";
  EXPECT_GE(ls.rejected_replay, 2 * static_cast<int>(heard.size()));
  EXPECT_GE(ls.rejected_bad_mic, 2 * 6);
  EXPECT_EQ(steps_not_autonomous, 0) << "a replay or forgery changed the mode";
  EXPECT_EQ(steps_moving, 0) << "a wheel turned with the e-stop latched";
  EXPECT_EQ(steps_not_estop, 0);
  // The genuine link still works: released, the robot explores again.
  base.release_estop();
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() != Driver::kEstop; }, 10.0));
  ASSERT_TRUE(
      run_until([&] { return run_->runtime().driver() == Driver::kAutonomy && moving(); }, 30.0))
      << "the genuine link did not recover after the attack";
  EXPECT_EQ(run_->world().collisions(), 0);
}

}  // namespace
}  // namespace rb5::robot
