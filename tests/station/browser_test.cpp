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
  /// `stamp()` is called on the reading thread as each line comes (thread-safe: the simulation's
  /// clock).
  NodeLines(const std::string& command, std::function<double()> stamp)
      : start_(std::chrono::steady_clock::now()),
        stamp_(std::move(stamp)),
        pipe_(::popen(command.c_str(), "r")) {
    if (pipe_) reader_ = std::thread([this] { read(); });
  }
  ~NodeLines() { close(); }
  bool ok() const { return pipe_ != nullptr; }
  /// Lines that came since the last call, each with its stamp.
  std::vector<std::pair<std::string, double>> take() {
    std::lock_guard lock(mutex_);
    std::vector<std::pair<std::string, double>> out(fresh_.begin(), fresh_.end());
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
      const double stamp_s = stamp_();
      std::lock_guard lock(mutex_);
      fresh_.emplace_back(s, stamp_s);
      char stamp[32];
      std::snprintf(stamp, sizeof stamp, "[%6.1f s] ", read_s);
      all_ += stamp + s + "\n";
    }
    std::lock_guard lock(mutex_);
    eof_ = true;
  }
  std::chrono::steady_clock::time_point start_;
  std::function<double()> stamp_;
  FILE* pipe_;
  std::thread reader_;
  std::mutex mutex_;
  std::deque<std::pair<std::string, double>> fresh_;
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

/// Runs browser_test.cjs against the fake robots' station and the simulated robot's;
/// `each_line(name, rest, stamp_s)` for each step line (`stamp_s`: the simulation's time when it
/// was read) and `meanwhile()` repeatedly until the script ends (the C++ side's part).
struct ScriptRun {
  int status = -1;
  std::string transcript;
  std::set<std::string> steps;
};
ScriptRun run_script(
    unsigned short fake_port, unsigned short sim_port, const std::function<double()>& stamp,
    const std::function<void(const std::string&, const std::string&, double)>& each_line,
    const std::function<void()>& meanwhile) {
  const std::string shots = std::string(RB5_SCREENSHOT_DIR);
  std::filesystem::create_directories(shots);
  const auto url = [](unsigned short port) {
    return "http://127.0.0.1:" + std::to_string(port) + "/";
  };
  const std::string command = "NODE_PATH='" + std::string(RB5_NODE_MODULES) + "' '" RB5_NODE "' '" +
                              std::string(RB5_SOURCE_DIR) + "/tests/station/browser_test.cjs' " +
                              url(fake_port) + " " + url(sim_port) + " '" + shots + "' 2>&1";
  ScriptRun out;
  NodeLines node(command, stamp);
  if (!node.ok()) return out;
  while (!node.finished()) {
    meanwhile();
    for (const auto& [s, stamp_s] : node.take()) {
      const std::string name = s.substr(0, s.find(' '));
      out.steps.insert(name);
      each_line(name, s.substr(std::min(s.size(), name.size() + 1)), stamp_s);
    }
  }
  out.status = node.close();
  out.transcript = node.transcript();
  std::printf("browser steps (time read, name, ms since node started):\n%s",
              out.transcript.c_str());
  return out;
}

/// How many drive commands `turn forward` robot `snapshot` accepted, and how many zeros after
/// the first of them.
struct DriveCount {
  int matching = 0;
  int zero_after = 0;
};
template <typename Snapshot>
DriveCount count_drive(const Snapshot& robot, int turn, int forward) {
  DriveCount c;
  for (const auto& m : robot.accepted) {
    if (const auto* d = std::get_if<radio::DriveCommand>(&m)) {
      if (d->forward == forward && d->turn == turn) ++c.matching;
      if (c.matching > 0 && d->forward == 0 && d->turn == 0) ++c.zero_after;
    }
  }
  return c;
}

/// Whether the station logged `event` with every field of `fields` equal (strings: contained).
bool station_logged(StationFixture& f, const std::string& event, const nlohmann::json& fields) {
  std::lock_guard lock(f.process().mutex());
  for (const auto& e : f.process().station().log().recent()) {
    if (e.value("event", "") != event) continue;
    bool all = true;
    for (const auto& [k, v] : fields.items()) {
      if (!e.contains(k))
        all = false;
      else if (v.is_string() && e[k].is_string())
        all = all && e[k].get<std::string>().find(v.get<std::string>()) != std::string::npos;
      else
        all = all && e[k] == v;
    }
    if (all) return true;
  }
  return false;
}

/// The simulated robot's true pose at `t_s` [s] (the trajectory's sample at or just before it).
Pose2 true_pose_at(const robot::SimRobotRun& run, double t_s) {
  Pose2 pose = run.trajectory().front().true_map;
  for (const auto& sample : run.trajectory()) {
    if (sample.time_s > t_s) break;
    pose = sample.true_map;
  }
  return pose;
}

/// The fake robots' side of the scenario: what each robot received, and what the server refused.
/// The input-event -> drive-frame-on-air latencies [ms] the station logged over `link`: at least
/// two (`why`), each positive and under a guard, each printed for the docs.
void check_latencies(const std::vector<double>& latency_ms, const char* link, const char* why) {
  ASSERT_GE(latency_ms.size(), 2u) << why;
  for (double ms : latency_ms) {
    EXPECT_GT(ms, 0.0);
    EXPECT_LT(ms, 3000.0);  // a guard: a loaded machine stalls the page for up to a second
    std::printf("input event -> drive frame on air (%s): %.1f ms\n", link, ms);
  }
}

void check_fake_robots(StationFixture& f, const ScriptRun& run, double click_x, double click_y) {
  EXPECT_TRUE(f.joined());
  // Robot 1: ArrowUp at the slider's 50 %, then the release's zero; the gamepad's stick 80 %
  // ahead (forward 40), then its release's zero; the map click's position; the latched e-stop.
  const auto robot1 = f.robot(0).snapshot();
  const DriveCount key = count_drive(robot1, 0, 50);
  EXPECT_GE(key.matching, 10) << "1 s of ArrowUp at 20 Hz\n" << run.transcript;
  EXPECT_GE(key.zero_after, 1) << "releasing the key must send a stop";
  const DriveCount pad = count_drive(robot1, 0, 40);
  EXPECT_GE(pad.matching, 2) << "0.6 s of the gamepad at 20 Hz (a loaded page sends fewer)\n"
                             << run.transcript;
  EXPECT_GE(pad.zero_after, 1) << "letting the gamepad's stick go must send a stop";
  int positions = 0;
  for (const auto& m : robot1.accepted) {
    if (const auto* p = std::get_if<radio::PositionCommand>(&m)) {
      ++positions;
      // The page rounds to 2 cm, the protocol carries 2 cm.
      EXPECT_NEAR(p->x_m, click_x, 0.03);
      EXPECT_NEAR(p->y_m, click_y, 0.03);
    }
  }
  EXPECT_EQ(positions, 1) << "one click, one position command\n" << run.transcript;
  EXPECT_EQ(count_drive(robot1, -50, 0).matching, 0) << "robot 2's turn went to robot 1";
  EXPECT_TRUE(robot1.output.estop_latched);
  // Robot 2: turned left (turn -50) on its own after its own take-over, and e-stopped.
  const auto robot2 = f.robot(1).snapshot();
  // (At least 2 of about 12: a loaded machine stalls the page's send timer; the point is which
  // robot gets them.)
  EXPECT_GE(count_drive(robot2, -50, 0).matching, 2) << "0.6 s of ArrowLeft\n" << run.transcript;
  EXPECT_EQ(count_drive(robot2, 0, 50).matching, 0) << "robot 1's drive went to robot 2";
  EXPECT_TRUE(robot2.output.estop_latched);
  // The server refused, not only the page: the viewer's take-over, the wrong password, the
  // WebSocket without a session and the one from another origin.
  EXPECT_TRUE(station_logged(f, "refused", {{"user", "vera"}, {"command", "take_over"}}));
  EXPECT_TRUE(station_logged(f, "login_failed", {{"user", "alice"}}));
  EXPECT_TRUE(station_logged(f, "ws_refused", {{"error", "no session"}}));
  EXPECT_TRUE(station_logged(f, "ws_refused", {{"origin", "http://127.0.0.1:"}}));
  // The command latency over UDP: the key event (the page's clock) to the drive frame leaving
  // the station for the radio (the station's clock; the same machine).
  check_latencies(f.logged("drive_on_air", "from_input_ms"), "UDP",
                  "the key press and the release each reach the air");
}

/// The peak of the forward speed [m/s] or turn rate [rad/s] over the trajectory's 0.5 s windows
/// inside [t0_s, t1_s]: the motion a command gave once in force, whatever the link's and the
/// page's delays.
double peak_rate(const robot::SimRobotRun& run, double t0_s, double t1_s, bool turn) {
  constexpr double kWindowS = 0.5;
  const auto& tr = run.trajectory();
  double peak = 0.0;
  for (std::size_t i = 0, j = 0; i < tr.size(); ++i) {
    if (tr[i].time_s < t0_s) continue;
    j = std::max(j, i);
    while (j < tr.size() && tr[j].time_s < tr[i].time_s + kWindowS) ++j;
    if (j >= tr.size() || tr[j].time_s > t1_s) break;
    const Pose2& a = tr[i].true_map;
    const Pose2& b = tr[j].true_map;
    const double dt = tr[j].time_s - tr[i].time_s;
    const double rate =
        turn ? wrap_angle(b.yaw_rad - a.yaw_rad) / dt
             : ((b.x_m - a.x_m) * std::cos(a.yaw_rad) + (b.y_m - a.y_m) * std::sin(a.yaw_rad)) / dt;
    if (std::abs(rate) > std::abs(peak)) peak = rate;
  }
  return peak;
}

/// The simulated robot's side: the true pose at the moments the page reported (the
/// simulation's time when each line came) and the wheels' changes (`wheels`: simulated time,
/// moving or not, each time that changed; `estop_s`: the first step after the station got the
/// e-stop).
void check_simulated_robot(StationWithSimRobot& sim, const ScriptRun& run,
                           std::map<std::string, Moment>& at,
                           std::map<std::string, std::string>& text,
                           const std::vector<std::pair<double, bool>>& wheels, double estop_s) {
  const robot::SimRobotRun& r = *sim.run_;
  // The simulated robot on the page. Where the page draws it (its telemetry, the SLAM pose) is
  // where the simulator's true pose was within the 3 s before.
  for (const char* name : {"pose-start", "pose-moved"}) {
    ASSERT_TRUE(at.count(name)) << name << "\n" << run.transcript;
    double x = 0, y = 0, yaw = 0;
    int red = 0, green = 0, blue = 0;
    std::istringstream in(text[name]);
    in >> x >> y >> yaw >> red >> green >> blue;
    double nearest_m = 1e9;
    for (const auto& s : r.trajectory())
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
  // clockwise 0.32 rad/s (max_turn_rate_radps 0.8); ArrowDown: forward -50, 0.25 m/s back. The peak
  // rates over 0.5 s of simulated time while each was held (the page, the LoRa drive slot and
  // the wheels' ramp delay the start; a loaded machine delays the page).
  ASSERT_TRUE(at.count("drag-start") && at.count("drag-end")) << run.transcript;
  const double turn_radps = peak_rate(r, at["drag-start"].t_s, at["drag-end"].t_s, true);
  EXPECT_LT(turn_radps, -0.15) << "the stick right turns the robot clockwise";
  EXPECT_GT(turn_radps, -0.4) << "no faster than the stick says";
  ASSERT_GE(estop_s, 0.0) << "the station never received the e-stop\n" << run.transcript;
  ASSERT_TRUE(at.count("back-start")) << run.transcript;
  const double ahead_mps = peak_rate(r, at["back-start"].t_s, estop_s, false);
  EXPECT_LT(ahead_mps, -0.15) << "ArrowDown drives it backwards";
  EXPECT_GT(ahead_mps, -0.3) << "no faster than the key and the slider say";
  // E-stop while ArrowDown is still held: the wheels stop within 1 s of the station getting it
  // and stay stopped until the release.
  double stopped_s = -1.0;
  bool moving = false, moved_again = false;
  const double released_s = at.count("released") ? at["released"].t_s : 1e9;
  for (const auto& [t, m] : wheels) {
    if (t <= estop_s) {
      moving = m;
      continue;
    }
    if (t >= released_s) break;
    if (!m && stopped_s < 0.0) stopped_s = t;
    if (m && stopped_s >= 0.0) moved_again = true;
  }
  if (!moving && stopped_s < 0.0) stopped_s = estop_s;  // already standing
  ASSERT_GE(stopped_s, 0.0) << "the wheels never stopped after the e-stop";
  EXPECT_LT(stopped_s - estop_s, 1.0);
  EXPECT_FALSE(moved_again) << "the wheels moved again before the release";
  EXPECT_TRUE(at.count("sim-estop-seen")) << run.transcript;
  std::printf(
      "simulated robot (LoRa SF7/125): peak %.2f rad/s with the stick, %.2f m/s with ArrowDown, "
      "wheels stopped %.2f s after the station got the e-stop\n",
      turn_radps, ahead_mps, stopped_s - estop_s);
  // Released and handed back, it explores again: the true pose moves on under autonomy.
  ASSERT_TRUE(at.count("handed-back-again") && at.count("explores-again")) << run.transcript;
  const Pose2& c = at["handed-back-again"].true_map;
  const Pose2& d = at["explores-again"].true_map;
  EXPECT_GT(std::hypot(d.x_m - c.x_m, d.y_m - c.y_m), 0.1)
      << "the robot moved on its own after the hand-back";
  EXPECT_EQ(sim.run_->runtime().driver(), robot::Driver::kAutonomy);
  std::printf("simulation: %.1f s simulated\n", r.time_s());
  // The command latency over the emulated LoRa at SF7/125: the joystick's or key's event (the
  // page's clock) to the drive frame leaving the station for the base module (the station's
  // clock; the same machine); then 41.2 ms on air.
  check_latencies(sim.logged("drive_on_air", "from_input_ms"), "emulated LoRa SF7/125",
                  "the stick and the key each reach the air");
}

// Everything in one node and one Chromium (their start is most of a browser test's time on a
// loaded machine), the two pages side by side: a station with two fake robots (RobotLinks over
// UDP) and `rb5 explore --station`'s (the simulated robot over the emulated RN2903 pair at
// SF7/125 kHz, in real time).
TEST(StationBrowser, FakeRobotsAndTheSimulatedRobotOnThePage) {
  if (const auto why = browser_missing(); !why.empty()) GTEST_SKIP() << why;
  // Telemetry every 0.5 s: the pages wait for what the robots report (telemetry, manual mode,
  // the latch) several times. The browser starts while the robots join (the pages wait). The
  // simulated robot holds at its start until its page hands it back.
  FixtureOptions options;
  options.robots = 2;
  options.telemetry_interval_s = 0.5;
  StationFixture f(options);
  StationWithSimRobot sim(world_file("slot-dead-end.yaml"), 1.0, 0.5, SimStationLinkKind::lora);
  double click_x = 0.0, click_y = 0.0;
  std::map<std::string, Moment> at;             ///< sim step name -> when it was read
  std::map<std::string, std::string> text;      ///< step name -> the rest of its line
  std::vector<std::pair<double, bool>> wheels;  ///< simulated time, moving: each change
  double estop_s = -1.0;                        ///< the first step after the station got the e-stop
  std::size_t log_seen = 0;                     ///< the station's log read up to
  const ScriptRun run = run_script(
      f.port(), sim.process_->port(), [&] { return sim.run_time_s(); },
      [&](const std::string& name, const std::string& rest, double stamp_s) {
        if (name == "robot-seen")
          f.robot(0).request_help({radio::HelpReason::recovery_failed, 1.0, 2.0});
        if (name == "map-click") std::istringstream(rest) >> click_x >> click_y;
        at[name] = {stamp_s, {}};
        text[name] = rest;
      },
      [&] {
        // The simulation runs until the script ends (its waits time out); each tick the
        // wheels and the station's log (for the e-stop's arrival) are watched.
        const auto watch = [&] {
          if (estop_s < 0.0) {
            sim.with_station([&](Station& s) {
              for (const auto& e : s.events_since(log_seen, &log_seen))
                if (e.value("event", "") == "control" &&
                    e.dump().find("emergency_stop") != std::string::npos)
                  estop_s = sim.run_->time_s();
            });
          }
          const bool moving = sim.run_->teensy().moving();
          if (wheels.empty() || wheels.back().second != moving)
            wheels.emplace_back(sim.run_->time_s(), moving);
          return false;
        };
        if (!sim.run_until(watch, 0.02)) std::this_thread::sleep_for(10ms);
      });
  EXPECT_EQ(run.status, 0) << run.transcript;
  EXPECT_TRUE(run.steps.count("done-fake")) << run.transcript;
  EXPECT_TRUE(run.steps.count("done-sim")) << run.transcript;
  check_fake_robots(f, run, click_x, click_y);
  for (auto& [name, moment] : at) moment.true_map = true_pose_at(*sim.run_, moment.t_s);
  check_simulated_robot(sim, run, at, text, wheels, estop_s);
}

}  // namespace
}  // namespace rb5::station::testing
