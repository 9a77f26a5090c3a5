// The page in a real browser: headless Chromium driven by playwright-core (browser_test.cjs).
// Against a station over UDP with a real RobotLink: the robot appears, its help request raises
// the alert, the keyboard drives it after a take-over (checked on the robot's side), and the
// e-stop shows as latched once the robot reports it. Against a station with the simulated robot
// (`rb5 robot --sim`, station_sim_fixture.hpp, real time): the robot is drawn where the
// simulator's true pose is, hand back makes it explore, the joystick turns it the way the stick
// says, the keyboard drives it forward and the e-stop stops it within 1 s (on the true pose).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "station_fixture.hpp"
#include "station_sim_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;

/// The node script's stdout, read on a thread (the test's thread steps the simulation).
class NodeLines {
 public:
  explicit NodeLines(const std::string& command)
      : start_(std::chrono::steady_clock::now()), pipe_(::popen(command.c_str(), "r")) {
    if (pipe_) reader_ = std::thread([this] { read(); });
  }
  ~NodeLines() { close(); }
  bool ok() const { return pipe_ != nullptr; }
  /// Lines that came since the last call.
  std::vector<std::string> take() {
    std::lock_guard lock(mutex_);
    std::vector<std::string> out(fresh_.begin(), fresh_.end());
    fresh_.clear();
    return out;
  }
  bool finished() {
    std::lock_guard lock(mutex_);
    return eof_;
  }
  /// Waits for the script to end; its exit status.
  int close() {
    if (reader_.joinable()) reader_.join();
    if (pipe_) status_ = ::pclose(pipe_);
    pipe_ = nullptr;
    return status_;
  }
  std::string transcript() {
    std::lock_guard lock(mutex_);
    return all_;
  }

 private:
  void read() {
    char line[4096];
    while (std::fgets(line, sizeof line, pipe_)) {
      std::string s(line);
      while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
      const double read_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::lock_guard lock(mutex_);
      fresh_.push_back(s);
      char stamp[32];
      std::snprintf(stamp, sizeof stamp, "[%6.1f s] ", read_s);
      all_ += stamp + s + "\n";
    }
    std::lock_guard lock(mutex_);
    eof_ = true;
  }
  std::chrono::steady_clock::time_point start_;
  FILE* pipe_;
  std::thread reader_;
  std::mutex mutex_;
  std::deque<std::string> fresh_;
  std::string all_;
  bool eof_ = false;
  int status_ = -1;
};

/// The simulated robot's true pose at the moment a step line was read.
struct Moment {
  double t_s = 0.0;
  Pose2 true_map;
};

/// Why the browser tests cannot run here ("" when they can).
std::string browser_missing() {
  if (std::filesystem::exists(RB5_CHROMIUM) && std::filesystem::exists(RB5_PLAYWRIGHT)) return {};
  return std::string("needs ") + RB5_CHROMIUM + " and " + RB5_PLAYWRIGHT +
         " (scripts/setup.sh installs chromium and npm; the build runs npm ci)";
}

/// Runs browser_test.cjs in `mode` against `port`; `each_line(name, rest)` for each step line
/// and `meanwhile()` repeatedly until the script ends (the C++ side's part of the scenario).
struct ScriptRun {
  int status = -1;
  std::string transcript;
  std::set<std::string> steps;
};
ScriptRun run_script(const std::string& mode, unsigned short port,
                     const std::function<void(const std::string&, const std::string&)>& each_line,
                     const std::function<void()>& meanwhile) {
  const std::string shots = std::string(RB5_SCREENSHOT_DIR);
  std::filesystem::create_directories(shots);
  const std::string command = "NODE_PATH='" + std::string(RB5_NODE_MODULES) + "' '" RB5_NODE "' '" +
                              std::string(RB5_SOURCE_DIR) + "/tests/station/browser_test.cjs' " +
                              mode + " http://127.0.0.1:" + std::to_string(port) + "/ '" + shots +
                              "' 2>&1";
  ScriptRun out;
  NodeLines node(command);
  if (!node.ok()) return out;
  while (!node.finished()) {
    meanwhile();
    for (const std::string& s : node.take()) {
      const std::string name = s.substr(0, s.find(' '));
      out.steps.insert(name);
      each_line(name, s.substr(std::min(s.size(), name.size() + 1)));
    }
  }
  out.status = node.close();
  out.transcript = node.transcript();
  std::printf("browser steps (time read, name, ms since node started):\n%s",
              out.transcript.c_str());
  return out;
}

TEST(StationBrowser, WatchHelpTakeOverDriveAndEstop) {
  if (const auto why = browser_missing(); !why.empty()) GTEST_SKIP() << why;
  // Telemetry every 0.5 s: the page waits for what the robot reports (telemetry, manual mode,
  // the latch) three times. The browser starts while the robot joins (the page waits for it).
  FixtureOptions options;
  options.telemetry_interval_s = 0.5;
  StationFixture f(options);
  const ScriptRun run = run_script(
      "fake", f.port(),
      [&](const std::string& name, const std::string&) {
        if (name == "robot-seen")
          f.robot(0).request_help({radio::HelpReason::recovery_failed, 1.0, 2.0});
      },
      [] { std::this_thread::sleep_for(10ms); });
  EXPECT_EQ(run.status, 0) << run.transcript;
  EXPECT_TRUE(run.steps.count("done")) << run.transcript;
  EXPECT_TRUE(f.joined());
  // The robot's side: drive commands ahead at the slider's 50 %, then the release's zero, and
  // the latched e-stop.
  const auto robot = f.robot(0).snapshot();
  int ahead = 0, zero_after = 0;
  for (const auto& m : robot.accepted) {
    if (const auto* d = std::get_if<radio::DriveCommand>(&m)) {
      if (d->forward == 50 && d->turn == 0) ++ahead;
      if (ahead > 0 && d->forward == 0 && d->turn == 0) ++zero_after;
    }
  }
  EXPECT_GE(ahead, 10) << "1 s of ArrowUp at 20 Hz\n" << run.transcript;
  EXPECT_GE(zero_after, 1) << "releasing the key must send a stop";
  EXPECT_TRUE(robot.output.estop_latched);
  // The command latency over UDP: the key event (the page's clock) to the drive frame leaving
  // the station for the radio (the station's clock; the same machine).
  const auto latency = f.logged("drive_on_air", "from_input_ms");
  ASSERT_GE(latency.size(), 2u) << "the key press and the release each reach the air";
  for (double ms : latency) {
    EXPECT_GT(ms, 0.0);
    EXPECT_LT(ms, 1000.0);
    std::printf("key event -> drive frame on air (UDP): %.1f ms\n", ms);
  }
}

TEST(StationBrowser, TheSimulatedRobotIsDrawnWhereItIsAndDrivesAsTheStickSays) {
  if (const auto why = browser_missing(); !why.empty()) GTEST_SKIP() << why;
  // Real time (the page and the person are on the wall clock), telemetry every 0.5 s; the
  // robot holds at its start until the page hands it back.
  StationWithSimRobot sim(world_file("slot-dead-end.yaml"), 1.0, 0.5);
  std::map<std::string, Moment> at;         ///< step name -> when it was read
  std::map<std::string, std::string> text;  ///< step name -> the rest of its line
  double stopped_since_s = -1.0;            ///< the wheels stopped since (after the e-stop)
  const ScriptRun run = run_script(
      "sim", sim.process_->port(),
      [&](const std::string& name, const std::string& rest) {
        at[name] = {sim.run_->time_s(), sim.run_->world().true_pose()};
        text[name] = rest;
      },
      [&] {
        // The simulation runs until the script ends (its own waits time out).
        if (!sim.run_until([] { return false; }, 0.02)) std::this_thread::sleep_for(10ms);
        if (!at.count("estop-click")) return;
        if (sim.run_->teensy().moving())
          stopped_since_s = -1.0;
        else if (stopped_since_s < 0.0)
          stopped_since_s = sim.run_->time_s();
      });
  EXPECT_EQ(run.status, 0) << run.transcript;
  EXPECT_TRUE(run.steps.count("done")) << run.transcript;
  // The simulated robot on the page. Where the page draws it (its telemetry, every 2 s, the SLAM
  // pose) is where the simulator's true pose was within the last telemetry period.
  for (const char* name : {"pose-start", "pose-moved"}) {
    ASSERT_TRUE(at.count(name)) << name << "\n" << run.transcript;
    double x = 0, y = 0, yaw = 0;
    int red = 0, green = 0, blue = 0;
    std::istringstream in(text[name]);
    in >> x >> y >> yaw >> red >> green >> blue;
    double nearest_m = 1e9;
    for (const auto& s : sim.run_->trajectory())
      if (s.time_s <= at[name].t_s && s.time_s >= at[name].t_s - 3.0)
        nearest_m = std::min(nearest_m, std::hypot(s.true_map.x_m - x, s.true_map.y_m - y));
    EXPECT_LT(nearest_m, 0.25) << name << ": the page draws the robot at (" << x << ", " << y
                               << "), the true pose was farther in the 3 s before";
    // The marker drawn there in the robot's colour (#1565c0).
    EXPECT_NEAR(red, 0x15, 40) << name;
    EXPECT_NEAR(green, 0x65, 40) << name;
    EXPECT_NEAR(blue, 0xc0, 40) << name;
  }
  // The joystick dragged right by 60 of its 75 px radius at the slider's 50 %: turn 40, a
  // clockwise 0.32 rad/s (max_turn_rate_radps 0.8); ArrowUp: forward 50, 0.25 m/s. Rates over
  // the simulated time between the steps (the simulation may lag the wall on a busy machine);
  // the first ~0.1 s of each goes to the link and the wheels' ramp.
  ASSERT_TRUE(at.count("drag-start") && at.count("drag-end")) << run.transcript;
  const double drag_s = at["drag-end"].t_s - at["drag-start"].t_s;
  ASSERT_GT(drag_s, 0.3);
  const double turned_rad =
      wrap_angle(at["drag-end"].true_map.yaw_rad - at["drag-start"].true_map.yaw_rad);
  EXPECT_LT(turned_rad / drag_s, -0.1) << "the stick right turns the robot clockwise";
  EXPECT_GT(turned_rad / drag_s, -0.4) << "no faster than the stick says";
  ASSERT_TRUE(at.count("forward-start") && at.count("estop-click")) << run.transcript;
  const double forward_s = at["estop-click"].t_s - at["forward-start"].t_s;
  ASSERT_GT(forward_s, 0.3);
  const Pose2& a = at["forward-start"].true_map;
  const Pose2& b = at["estop-click"].true_map;
  const double ahead_m =
      (b.x_m - a.x_m) * std::cos(a.yaw_rad) + (b.y_m - a.y_m) * std::sin(a.yaw_rad);
  EXPECT_GT(ahead_m / forward_s, 0.08) << "ArrowUp drives it forward";
  EXPECT_LT(ahead_m / forward_s, 0.3) << "no faster than the key and the slider say";
  // E-stop while ArrowUp is still held: the wheels stop within 1 s and stay stopped.
  ASSERT_GE(stopped_since_s, 0.0) << "the wheels never stopped after the e-stop";
  EXPECT_LT(stopped_since_s - at["estop-click"].t_s, 1.0);
  EXPECT_TRUE(at.count("sim-estop-seen")) << run.transcript;
  std::printf(
      "simulated robot: turned %.2f rad with the stick, %.2f m ahead with ArrowUp, "
      "stopped %.2f s after the e-stop click\n",
      turned_rad, ahead_m, stopped_since_s - at["estop-click"].t_s);
}

}  // namespace
}  // namespace rb5::station::testing
