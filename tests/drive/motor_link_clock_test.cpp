// MotorLink on a simulated clock (issue 12: the robot program runs the link on the simulation's
// clock): every period and lifetime follows the clock the link is given, not the wall, and
// update(0 ms) reads what the board sent. The board is the firmware core behind a pty, stepped on
// the same clock.
#include <gtest/gtest.h>

#include <array>
#include <chrono>

#include "common/clock.hpp"
#include "core/motor_controller.hpp"
#include "drive/motor_link.hpp"
#include "pty_board.hpp"
#include "serial/pseudo_terminal.hpp"

namespace rb5 {
namespace {

using namespace std::chrono_literals;
using testing::PtyBoard;

MotorLinkOptions options_for(const std::string& device) {
  MotorLinkOptions o;
  o.serial.device = device;
  return o;
}

TEST(MotorLinkClock, ConfigRetriesFollowTheSimulatedClock) {
  // No board answers: CONFIG is re-sent every config_retry_period (200 ms) of the link's clock.
  // 1 s simulated in 100 updates takes a few ms of wall: on the wall clock it would be sent once.
  PseudoTerminal pty;
  ManualClock clock;
  MotorLink link(options_for(pty.slave_path()), clock);
  std::array<std::uint8_t, 512> sink{};
  for (int i = 0; i <= 100; ++i) {
    link.update(0ms);
    while (pty.read_master(sink, 0ms) > 0) {
    }
    clock.advance(10ms);
  }
  // t = 0, 0.2, ..., 1.0 s
  EXPECT_GE(link.stats().configs_sent, 5u);
  EXPECT_LE(link.stats().configs_sent, 6u);
}

TEST(MotorLinkClock, CommandExpiresAfterItsLifetimeOnTheSimulatedClock) {
  PtyBoard board;
  ManualClock clock;
  MotorLink link(options_for(board.pty.slave_path()), clock);
  std::uint32_t board_ms = 0;
  auto run_for = [&](int ticks, bool refresh) {
    for (int i = 0; i < ticks; ++i) {
      if (refresh) link.set_command({0.3, 0.0});
      link.update(0ms);
      board.step(board_ms);
      clock.advance(10ms);
      board_ms += 10;
    }
  };
  run_for(50, true);  // 0.5 s: configured, driving
  ASSERT_TRUE(link.configured());
  // update(0 ms) reads STATUS: the link is up on the simulated clock.
  EXPECT_TRUE(link.link_up());
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kVelocity);
  run_for(45, false);  // 0.45 s without a refresh: still within command_lifetime (500 ms)
  EXPECT_EQ(link.stats().commands_expired, 0u);
  run_for(10, false);  // past 0.5 s: replaced by STOP
  EXPECT_EQ(link.stats().commands_expired, 1u);
  run_for(10, false);
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kStopped);
  // The board's watchdog never tripped: the host's STOP came first, in simulated time.
  EXPECT_EQ(board.core.watchdog_trips(), 0u);
}

TEST(MotorLinkClock, StatusTimeoutFollowsTheSimulatedClock) {
  PtyBoard board;
  ManualClock clock;
  MotorLink link(options_for(board.pty.slave_path()), clock);
  for (std::uint32_t ms = 0; ms < 500; ms += 10) {
    link.update(0ms);
    board.step(ms);
    clock.advance(10ms);
  }
  ASSERT_TRUE(link.link_up());
  // The board goes quiet (not stepped); 300 ms simulated later the link is down, at once in wall.
  clock.advance(310ms);
  link.update(0ms);
  EXPECT_FALSE(link.link_up());
}

}  // namespace
}  // namespace rb5
