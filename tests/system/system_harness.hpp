// The whole robot (`rb5 robot --sim`) in a test: SimRobotRun on a shipped world in a fresh
// folder (its pty links), events kept in memory.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "config/config.hpp"
#include "robot/sim_robot_run.hpp"
#include "sim/world_loader.hpp"
#include "sim/world_paths.hpp"

namespace rb5::robot::testing {

class SystemTest : public ::testing::Test {
 public:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rb5_system_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    run_.reset();
    std::filesystem::remove_all(dir_);
  }
  void start(const std::string& world_name, SimRunOptions options = {}) {
    sim::WorldLoadOptions load;
    load.robot = core_.robot;
    world_ =
        std::make_unique<sim::World>(sim::load_world(sim::resolve_world_path(world_name), load));
    options.work_dir = dir_.string();
    log_ = std::make_unique<EventLog>(&events_, 0);
    run_ = std::make_unique<SimRobotRun>(*world_, core_, options, *log_);
  }
  /// Steps until `condition` or `max_s` more simulated seconds; false on the time limit.
  bool run_until(const std::function<bool()>& condition, double max_s) {
    const double end_s = run_->time_s() + max_s;
    while (run_->time_s() < end_s) {
      if (condition()) return true;
      if (!run_->step()) return condition();
      check_motion();
    }
    return condition();
  }
  void run_for(double s) {
    run_until([] { return false; }, s);
  }
  /// Nothing non-finite ever reaches the motors.
  void check_motion() {
    const WheelCommand m = run_->wheel_motion();
    ASSERT_TRUE(std::isfinite(m.linear_mps) && std::isfinite(m.angular_radps))
        << "non-finite wheel motion at t = " << run_->time_s();
  }
  bool moving() const { return run_->teensy().moving(); }
  /// A slow Jetson: once `armed` is set, the next Explorer::update() takes `slow_s` of simulated
  /// time (bounded in wall time, so that a failing test cannot hang its teardown). The caller
  /// turns lock-step planning off for the simulation to run meanwhile.
  void make_next_planning_step_slow(std::atomic<bool>& armed, double slow_s = 3.0) {
    const ManualClock& clock = run_->clock();
    run_->runtime().set_before_update([&armed, &clock, slow_s] {
      if (!armed.exchange(false)) return;
      const auto until = clock.now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(slow_s));
      const auto wall_limit = std::chrono::steady_clock::now() + std::chrono::seconds(20);
      while (clock.now() < until && std::chrono::steady_clock::now() < wall_limit) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  std::string events() const { return events_.str(); }
  int count_events(const std::string& needle) const {
    const std::string text = events_.str();
    int n = 0;
    for (std::size_t p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1))
      ++n;
    return n;
  }

  Config core_;
  std::filesystem::path dir_;
  std::unique_ptr<sim::World> world_;
  std::ostringstream events_;
  std::unique_ptr<EventLog> log_;
  std::unique_ptr<SimRobotRun> run_;
};

}  // namespace rb5::robot::testing
