// Fault injection on the host link against the real emulator (issue 9): a caller that stops
// refreshing its command, a host that falls silent, a board that resets behind an open port,
// a direction change while driving.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "common/clock.hpp"
#include "drive/motor_link.hpp"
#include "motor_link_fixture.hpp"
#include "pty_board.hpp"

namespace rb5 {
namespace {

using namespace std::chrono_literals;
using testing::first_after;
using testing::MotorLinkTest;

TEST_F(MotorLinkTest, WatchdogStopsTheBoardWhenTheHostFallsSilent) {
  auto emu = start_emulator();
  MotorLink link(options());
  run(link, 600ms, [&] { link.set_command({0.4, 0.2}); });
  ASSERT_TRUE(link.link_up());
  ASSERT_GT(link.latest_status()->output_left, 0);
  // The host process "hangs": no more update(), so no frames.
  const auto stopped = emu->wait_for_event("motors_stopped", 2s);
  ASSERT_TRUE(stopped.has_value());
  const auto trip = std::find_if(emu->events().begin(), emu->events().end(),
                                 [](const auto& e) { return e["event"] == "watchdog_stop"; });
  ASSERT_NE(trip, emu->events().end());
  const int since = (*trip)["ms_since_last_valid"];
  const int zero_since = (*stopped)["ms_since_last_valid"];
  std::printf("watchdog_stop after %d ms, motors at zero %d ms after the last valid frame\n", since,
              zero_since);
  EXPECT_GE(since, 300);
  // 300 ms + one 10 ms tick; the exact bound holds in simulated time (motor_controller_test).
  // Here the emulator runs in real time on a shared machine: allow its scheduling jitter.
  EXPECT_LE(zero_since, 300 + 10 + 40);
  EXPECT_EQ((*stopped)["mode"], "watchdog");
  // The board reports the trip once the host talks again.
  link.update(200ms);
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->watchdog_trips, 1);
}

TEST(MotorLinkLifetime, ACommandSetOnceIsNotResentPastItsLifetime) {
  // Issue 9: a hung planner behind a live link thread drove the robot forever, because the
  // link re-sent the last command. Set once, never refreshed: STOP after command_lifetime. On a
  // simulated clock (the board: the firmware core behind a pty, stepped on the same clock), so
  // the bound is exact whatever the machine's load.
  testing::PtyBoard board;
  ManualClock clock;
  MotorLinkOptions o;
  o.serial.device = board.pty.slave_path();
  o.command_lifetime = 400ms;
  MotorLink link(o, clock);
  int t_ms = 0;
  std::optional<int> moving_ms, stopped_ms, zero_ms;
  auto run_for = [&](int ms) {
    for (const int end = t_ms + ms; t_ms < end; t_ms += 10) {
      link.update(0ms);
      board.step(static_cast<std::uint32_t>(t_ms));
      const motor::Mode mode = board.core.mode();
      if (!moving_ms && mode == motor::Mode::kVelocity) moving_ms = t_ms;
      if (moving_ms && !stopped_ms && mode == motor::Mode::kStopped) stopped_ms = t_ms;
      if (stopped_ms && !zero_ms && !board.core.moving()) zero_ms = t_ms;
      clock.advance(10ms);
    }
  };
  run_for(300);
  ASSERT_TRUE(link.configured());
  link.set_command({0.3, 0.0});
  const int set_ms = t_ms;
  run_for(1500);  // the link keeps running; nobody refreshes the command
  EXPECT_EQ(link.stats().commands_expired, 1u);
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kStopped);  // stopped by the host
  EXPECT_EQ(link.latest_status()->output_left, 0);
  EXPECT_EQ(board.core.watchdog_trips(), 0u);  // the host's STOP came before the watchdog
  ASSERT_TRUE(moving_ms && stopped_ms && zero_ms);
  std::printf("command set at %d ms, on the board at %d ms, STOP at %d ms, wheels at 0 at %d ms\n",
              set_ms, *moving_ms, *stopped_ms, *zero_ms);
  EXPECT_LE(*moving_ms - set_ms, 20);  // the next 10 ms update sends it, the board's step reads it
  // Lifetime 400 ms from the set, then the STOP goes out at the next update (10 ms steps).
  EXPECT_GE(*stopped_ms - set_ms, 400);
  EXPECT_LE(*stopped_ms - set_ms, 400 + 20);
  EXPECT_LE(*zero_ms - *stopped_ms, 300);  // STOP ramps (2.0/s from 0.3 m/s: 150 ms)
}

TEST_F(MotorLinkTest, ABoardResetBehindAnOpenPortIsReconfiguredBeforeItDrives) {
  // Issue 9: a Teensy that resets returns to its boot CONFIG silently. The emulator resets at
  // 1 s with the pty (a UART) left open; the link must notice, configure, then drive again.
  auto emu = start_emulator({"--reboot-at-s", "1.0"});
  MotorLinkOptions o = options();
  o.config = motor::Config{};
  o.config->max_speed_mmps = 150;  // so that the status shows the config is in force
  MotorLink link(o);
  run(link, 2000ms, [&] { link.set_command({0.3, 0.0}); });
  EXPECT_EQ(link.stats().board_resets, 1u);
  EXPECT_EQ(link.stats().opens, 1u);  // the port never closed
  EXPECT_TRUE(link.configured());
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kVelocity);
  EXPECT_EQ(link.latest_status()->target_left, 2500);  // 0.15 m/s: our limit, not the default
  EXPECT_EQ(link.latest_status()->config_generation, 1);
  emu->terminate();
  const auto& ev = emu->events();
  std::size_t reboot = 0;
  ASSERT_TRUE(first_after(
      ev, 0, [](const auto& e) { return e["event"] == "reboot"; }, &reboot));
  std::size_t config = 0;
  ASSERT_TRUE(first_after(
      ev, reboot, [](const auto& e) { return e["event"] == "config"; }, &config));
  // Nothing moved between the reset and the new CONFIG (drive frames still in flight are
  // ignored by the unconfigured board), and the robot drives again after it.
  for (std::size_t k = reboot; k < config; ++k) {
    EXPECT_NE(ev[k]["event"], "command") << ev[k].dump();
    EXPECT_NE(ev[k]["event"], "motors_moving") << ev[k].dump();
  }
  EXPECT_TRUE(first_after(ev, config, [](const auto& e) {
    return e["event"] == "command" && e["mode"] == "velocity";
  }));
}

TEST_F(MotorLinkTest, ADirectionChangeIsAppliedAtRest) {
  auto emu = start_emulator();
  MotorLink link(options());
  const auto drive = [&] { link.set_command({0.3, 0.0}); };
  run(link, 600ms, drive);
  ASSERT_EQ(link.latest_status()->mode, motor::Mode::kVelocity);
  motor::Config c;
  c.invert_mask = 0x07;  // the other side mirrored
  link.set_config(c);
  run(link, 1200ms, drive);
  EXPECT_TRUE(link.configured());
  // Sent at once, the CONFIG met a moving board and was refused; the link stopped and retried.
  EXPECT_GE(link.stats().configs_rejected, 1u);
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kVelocity);  // driving again
  emu->terminate();
  const auto& ev = emu->events();
  std::size_t config = 0;
  ASSERT_TRUE(first_after(
      ev, 1, [](const auto& e) { return e["event"] == "config"; }, &config));
  std::size_t k = 0;
  // The first config is the boot-default one at connect; find the second.
  ASSERT_TRUE(first_after(
      ev, config + 1, [](const auto& e) { return e["event"] == "config"; }, &k));
  EXPECT_TRUE(first_after(ev, 0, [](const auto& e) { return e["event"] == "config_rejected"; }));
  // The link stopped first: the motors were at rest when the board took the new directions.
  EXPECT_TRUE(
      first_after(ev, config + 1, [](const auto& e) { return e["event"] == "motors_stopped"; }));
  const auto stopped_at =
      first_after(ev, config + 1, [](const auto& e) { return e["event"] == "motors_stopped"; });
  EXPECT_LE(*stopped_at, ev[k]["t_ms"].get<int>());
}

}  // namespace
}  // namespace rb5
