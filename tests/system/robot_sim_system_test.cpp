// `rb5 robot --sim` as a whole system (issue 12): the runtime, its MotorLink over a pty to the
// firmware core, the RN2903 driver pair over the emulated LoRa channel, the simulated body moved
// by the board's wheel duties, the scripted person answering help requests over the radio.
// Exploration runs compare with `rb5 explore` (sim::Simulation) at the same settings.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "sim/simulation.hpp"
#include "system_harness.hpp"

namespace rb5::robot {
namespace {

using testing::SystemTest;

/// `rb5 explore --world W --latency 0 --busy 0 --seed S`: planning takes no simulated time, as in
/// the lock-step system run.
double explore_coverage(const sim::World& world, const Config& core, std::uint64_t seed,
                        double max_time_s) {
  // Both hallway-loop runs compare with the same reference: computed once per test program.
  static std::map<std::tuple<std::string, std::uint64_t, double>, double> computed;
  const auto key = std::make_tuple(world.name, seed, max_time_s);
  if (auto it = computed.find(key); it != computed.end()) return it->second;
  sim::SimulationConfig config;
  config.core = core;
  config.compute.planning_rate_hz = 1.0 / core.explorer.planning_period_s;
  config.compute.latency_mean_s = 0.0;
  config.compute.latency_jitter_s = 0.0;
  config.compute.busy_probability = 0.0;
  config.pose_mode = sim::PoseMode::kSlam;
  config.seed = seed;
  config.max_time_s = max_time_s;
  sim::Simulation simulation(world, config);
  simulation.run();
  std::printf("rb5 explore: %s, coverage %.3f, %d collisions, %d interventions, %.0f s\n",
              simulation.metrics().end_reason.c_str(), simulation.coverage(),
              simulation.metrics().collisions, simulation.metrics().interventions,
              simulation.time_s());
  return computed[key] = simulation.coverage();
}

nlohmann::json explore_world(SystemTest& t, const std::string& world, double max_time_s,
                             bool radio) {
  SimRunOptions options;
  options.max_time_s = max_time_s;
  options.radio = radio;
  // As fast as the machine runs it: every radio thread's wall time is held out of simulated
  // time (EmulatedRadioPair), so no speed cap is needed.
  options.max_speed = 1000.0;
  t.start(world, options);
  SimRobotRun& run = *t.run_;
  const auto wall0 = std::chrono::steady_clock::now();
  while (run.step()) {
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  run.shutdown();
  const nlohmann::json m = run.metrics();
  std::printf(
      "rb5 robot --sim %s: %s after %.0f s simulated in %.1f s wall (%.0fx): coverage "
      "%.3f, %d collisions, %d interventions, %d help requests, %d radio hold limits\n",
      world.c_str(), run.end_reason().c_str(), run.time_s(), wall_s, run.time_s() / wall_s,
      m["coverage"].get<double>(), m["collisions"].get<int>(), m["interventions"].get<int>(),
      m["stuck_events"].get<int>(), radio ? m["radio"]["hold_limits_hit"].get<int>() : 0);
  EXPECT_EQ(m["collisions"].get<int>(), 0);
  const double reference = explore_coverage(*t.world_, t.core_, 1, max_time_s);
  if (!radio && run.end_reason() == "stuck_without_radio") {
    // rb5 explore's person answers a help request; here nobody can: the run ends at the first
    // Stuck and its coverage is no comparison (hallway-loop, seed 1: stuck at 203 s, 33.7 %,
    // since the motor pty is waited for; docs/robot.md). What stays checked: it asked for help.
    EXPECT_GE(m["stuck_events"].get<int>(), 1);
    std::printf("no radio: stuck with nobody to help, coverage not compared (rb5 explore %.3f)\n",
                reference);
    return m;
  }
  EXPECT_NEAR(m["coverage"].get<double>(), reference, 0.02);
  if (!radio) return m;
  // Every intervention went over the emulated LoRa link: each help request the explorer made
  // reached the base station over the radio, and the person drove only through it.
  EXPECT_NE(run.base_station(), nullptr);
  if (run.base_station() == nullptr) return m;
  EXPECT_EQ(run.base_station()->help_requests() > 0,
            m["stuck_events"].get<int>() + m["standing_help_requests"].get<int>() > 0);
  EXPECT_EQ(static_cast<int>(run.base_station()->interventions().size()),
            m["interventions"].get<int>());
  if (m["interventions"].get<int>() > 0) {
    EXPECT_GT(m["radio"]["base_drive_frames"].get<int>(), 0);
  }
  EXPECT_GE(m["radio"]["robot_sessions"].get<int>(), 1);
  return m;
}

TEST_F(SystemTest, HallwayLoopExploredThroughTheMotorEmulator) {
  explore_world(*this, "hallway-loop", 900.0, false);
}

TEST_F(SystemTest, HallwayLoopExploredThroughTheEmulators) {
  explore_world(*this, "hallway-loop", 900.0, true);
}

// The tunnel needs help: the explorer gets stuck in it (rb5 explore: 4 interventions) and the
// person drives it out over LoRa each time.
TEST_F(SystemTest, HallwayTunnelExploredThroughTheEmulators) {
  const nlohmann::json m = explore_world(*this, "hallway-tunnel", 1200.0, true);
  EXPECT_GT(m["interventions"].get<int>(), 0);
}

// A long run keeps a bounded trajectory: at max_trajectory_samples every other sample goes and
// the period doubles (the soak's memory; 2 h at 0.25 s would be 28800 samples).
TEST_F(SystemTest, TheTrajectoryKeptStaysBoundedOnALongRun) {
  SimRunOptions o;
  o.radio = false;
  o.end_when_stuck = false;
  o.max_time_s = 30.0;
  o.max_speed = 1000.0;
  o.trajectory_period_s = 0.25;
  o.max_trajectory_samples = 3;
  EXPECT_THROW(start("hallway-loop", o), std::invalid_argument);  // [16 ..]
  o.max_trajectory_samples = 16;
  start("hallway-loop", o);
  while (run_->step()) {
  }
  const auto& t = run_->trajectory();
  ASSERT_GE(t.size(), 8u);
  EXPECT_LE(t.size(), 16u);
  EXPECT_DOUBLE_EQ(t.front().time_s, 0.0);
  EXPECT_GE(t.back().time_s, 30.0 - 1e-9);
  // 121 samples at 0.25 s thinned to one period 0.25 x 2^k apart (the final sample aside).
  const double period_s = t[1].time_s - t[0].time_s;
  EXPECT_GE(period_s, 2.0 - 1e-6);  // 16 samples cover 30 s at 2 s (0.25 x 2^3) or more
  const double doublings = std::log2(period_s / 0.25);
  EXPECT_NEAR(doublings, std::round(doublings), 1e-9);
  for (std::size_t i = 1; i + 1 < t.size(); ++i)
    EXPECT_NEAR(t[i].time_s - t[i - 1].time_s, period_s, 1e-6) << i;
}

// Run to run, the same seed gives the same whole-system run with the radio: the radios' holds
// (docs/robot.md), the motor pty waited for at each step (frame counts both ways), the links'
// nonces from the seed. Only a wall-clock guard firing (a thread starved for 1 s, or 200 ms on
// the pty) can make two runs differ; the test says so instead of comparing then.
TEST_F(SystemTest, TwoRunsWithTheSameSeedAreIdentical) {
  const auto run_once = [&](std::string& events_out, nlohmann::json& metrics_out) {
    SimRunOptions o;
    o.max_time_s = 30.0;
    o.max_speed = 1000.0;
    o.seed = 3;
    start("hallway-loop", o);
    while (run_->step()) {
    }
    run_->shutdown();
    std::vector<sim::TrajectorySample> trajectory = run_->trajectory();
    events_out = events();
    metrics_out = run_->metrics();
    run_.reset();
    events_.str("");
    return trajectory;
  };
  std::string events_a, events_b;
  nlohmann::json metrics_a, metrics_b;
  const auto a = run_once(events_a, metrics_a);
  const auto b = run_once(events_b, metrics_b);
  const long guards = metrics_a["radio"]["hold_limits_hit"].get<long>() +
                      metrics_b["radio"]["hold_limits_hit"].get<long>() +
                      metrics_a["motor_link"]["pty_waits_timed_out"].get<long>() +
                      metrics_b["motor_link"]["pty_waits_timed_out"].get<long>();
  std::printf("two runs, seed 3, 30 s: %zu / %zu samples, %zu / %zu bytes of events, %ld guards\n",
              a.size(), b.size(), events_a.size(), events_b.size(), guards);
  if (guards > 0) GTEST_SKIP() << "a wall-clock guard fired (machine starved): not comparable";
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].true_map.x_m, b[i].true_map.x_m) << "sample " << i;
    ASSERT_EQ(a[i].true_map.y_m, b[i].true_map.y_m) << "sample " << i;
    ASSERT_EQ(a[i].true_map.yaw_rad, b[i].true_map.yaw_rad) << "sample " << i;
    ASSERT_EQ(a[i].state, b[i].state) << "sample " << i;
  }
  EXPECT_EQ(events_a, events_b);
  EXPECT_EQ(metrics_a["radio"].dump(), metrics_b["radio"].dump());
  EXPECT_GT(a.back().distance_m, 1.0);  // it did drive
}

// The station engineer's take-over (`rb5 explore --station`, the browser scenario, on the
// station's slot-dead-end world): the robot explores to the slot and asks for help; the person
// takes over with the arrow keys over LoRa, drives ahead a little, presses the e-stop, releases
// it and hands back. There the robot's rear half stands on ground its camera never saw (beside
// its start), every turn sweeps it and the safety filter refuses it; the explorer does not ask
// again where it was helped (its help memory) and asked only after explorer.help_after_s, 90 s,
// telling the station "exploring" meanwhile. Now the runtime asks after
// RuntimeOptions::standing_help_after_s of standing and the person drives it on: it leaves the
// hand-back place within kProgressS of simulated time (standing_help_after_s 0: it stands 60 s).
TEST_F(SystemTest, AfterATakeOverWithTheKeysAndAHandBackTheRobotMovesOnOrAsksForHelp) {
  SimRunOptions o;
  o.max_time_s = 600.0;
  o.max_speed = 1000.0;
  if (const char* v = std::getenv("RB5_STANDING_HELP_AFTER_S"))
    o.standing_help_after_s = std::atof(v);
  start(RB5_STATION_WORLDS "/slot-dead-end.yaml", o);
  const auto moved_from = [&](const Pose2& from) {
    const Pose2 p = run_->world().true_pose();
    return std::hypot(p.x_m - from.x_m, p.y_m - from.y_m);
  };
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kAutonomy; }, 60.0))
      << "never explored over LoRa: " << run_->metrics()["radio"].dump();
  ASSERT_TRUE(run_until(
      [&] { return run_->runtime().explorer_status().state == ExplorerState::kStuck; }, 120.0))
      << "the robot never asked for help at the slot";
  // The person takes over (before the scripted person would), holds ArrowUp at the slider's
  // 50 % (forward 50) until the robot has moved 0.1 m, then presses the e-stop with the key held.
  SimBaseStation& base = *run_->base_station();
  base.drive_manually(radio::DriveCommand{0, 0});
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kManual; }, 10.0))
      << "the take-over never arrived over LoRa";
  base.drive_manually(radio::DriveCommand{0, 50});
  const Pose2 taken_over = run_->world().true_pose();
  ASSERT_TRUE(run_until([&] { return moved_from(taken_over) > 0.1; }, 10.0))
      << "the key's drive never moved the robot";
  base.press_estop(run_->time_s());
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kEstop; }, 10.0));
  run_for(1.0);
  // Released, the robot holds; the base station hands it back to autonomy.
  base.release_estop();
  ASSERT_TRUE(run_until([&] { return run_->runtime().driver() == Driver::kAutonomy; }, 20.0))
      << "the hand-back never arrived over LoRa";
  const double handed_back_s = run_->time_s();
  const Pose2 from = run_->world().true_pose();
  const int help_heard0 = base.help_requests();
  constexpr double kProgressS = 40.0;
  constexpr double kProgressM = 0.3;
  std::string states;
  double help_heard_s = -1.0;
  const bool moved = run_until(
      [&] {
        const std::string st = to_string(run_->runtime().explorer_status().state);
        if (states.size() < 300 && (states.size() < st.size() ||
                                    states.compare(states.size() - st.size(), st.size(), st) != 0))
          states += (states.empty() ? "" : " -> ") + st;
        if (help_heard_s < 0.0 && base.help_requests() > help_heard0) help_heard_s = run_->time_s();
        return moved_from(from) > kProgressM;
      },
      kProgressS);
  std::printf(
      "handed back at %.1f s at (%.2f, %.2f): %s %.1f m %.2f s later (help heard at the base "
      "%.2f s after the hand-back); explorer %s; %d standing help requests\n",
      handed_back_s, from.x_m, from.y_m, moved ? "moved" : "not moved", kProgressM,
      run_->time_s() - handed_back_s, help_heard_s < 0.0 ? -1.0 : help_heard_s - handed_back_s,
      states.c_str(), static_cast<int>(run_->runtime().counters().standing_help_requests));
  EXPECT_TRUE(moved) << "the robot stood " << kProgressS << " s after the hand-back (" << states
                     << ")";
  EXPECT_EQ(run_->world().collisions(), 0);
}

}  // namespace
}  // namespace rb5::robot
