// The page in a real browser: headless Chromium driven by playwright-core (browser_test.cjs)
// against the real station over UDP with a real RobotLink: the robot appears, its help request
// raises the alert, the keyboard drives it after a take-over (checked on the robot's side), and
// the e-stop shows as latched once the robot reports it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "station_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;

TEST(StationBrowser, WatchHelpTakeOverDriveAndEstop) {
  if (!std::filesystem::exists(RB5_CHROMIUM) || !std::filesystem::exists(RB5_PLAYWRIGHT))
    GTEST_SKIP() << "needs " << RB5_CHROMIUM << " and " << RB5_PLAYWRIGHT
                 << " (scripts/setup.sh installs chromium and npm; the build runs npm ci)";
  // Telemetry every 0.5 s: the page waits for what the robot reports (telemetry, manual mode,
  // the latch) three times. The browser starts while the robot joins (the page waits for it).
  FixtureOptions options;
  options.telemetry_interval_s = 0.5;
  StationFixture f(options);
  const std::string shots = std::string(RB5_SCREENSHOT_DIR);
  std::filesystem::create_directories(shots);
  const std::string command = "NODE_PATH='" + std::string(RB5_NODE_MODULES) + "' '" RB5_NODE "' '" +
                              std::string(RB5_SOURCE_DIR) + "/tests/station/browser_test.cjs' " +
                              "http://127.0.0.1:" + std::to_string(f.port()) + "/ '" + shots +
                              "' 2>&1";
  const auto started = std::chrono::steady_clock::now();
  FILE* node = ::popen(command.c_str(), "r");
  ASSERT_NE(node, nullptr);
  std::vector<std::string> steps;
  char line[4096];
  while (std::fgets(line, sizeof line, node)) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    steps.push_back(s);
    if (s.rfind("robot-seen ", 0) == 0)
      f.robot(0).request_help({radio::HelpReason::recovery_failed, 1.0, 2.0});
  }
  const int status = ::pclose(node);
  std::printf("node ran %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  std::string transcript;
  for (const auto& s : steps) transcript += s + "\n";
  std::printf("browser steps (name, ms since node started):\n%s", transcript.c_str());
  EXPECT_TRUE(f.joined());
  EXPECT_EQ(status, 0) << transcript;
  ASSERT_FALSE(steps.empty());
  EXPECT_TRUE(std::any_of(steps.begin(), steps.end(), [](const std::string& s) {
    return s.rfind("done ", 0) == 0;
  })) << transcript;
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
  EXPECT_GE(ahead, 10) << "1 s of ArrowUp at 20 Hz\n" << transcript;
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

}  // namespace
}  // namespace rb5::station::testing
