// Host <-> board over a real pseudo-terminal: MotorLink against the real rb5-motor-emulator
// binary (the firmware core behind a pty), reading the emulator's JSON events from its stdout.
#include "drive/motor_link.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include "core/frame_parser.hpp"
#include "motor_link_fixture.hpp"
#include "serial/serial_port.hpp"

namespace rb5 {
namespace {

using namespace std::chrono_literals;
using testing::MotorLinkTest;

TEST_F(MotorLinkTest, RoundTripAndStatusAtItsRate) {
  auto emu = start_emulator();
  MotorLink link(options());
  run(link, 300ms);  // connect, first STATUS
  ASSERT_TRUE(link.connected());
  ASSERT_TRUE(link.link_up());
  const auto before = link.stats().status_received;
  run(link, 1000ms);
  const auto per_second = link.stats().status_received - before;
  // 50 ms period: 20 per second (a little slack for scheduling on a loaded CI machine).
  EXPECT_GE(per_second, 17u);
  EXPECT_LE(per_second, 22u);
  EXPECT_EQ(link.stats().status_lost, 0u);
  EXPECT_EQ(link.stats().rx.errors(), 0u);
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kIdle);
  EXPECT_EQ(link.latest_status()->firmware_minor, 2);
  EXPECT_TRUE(link.configured());  // the boot defaults, under the link's session
  EXPECT_NEAR(link.latest_status()->battery_mv, 25600, 10);

  const auto drive = [&] { link.set_command({0.3, 0.0}); };  // 0.5 duty per side
  run(link, 500ms, drive);
  const auto s1 = *link.latest_status();
  EXPECT_EQ(s1.mode, motor::Mode::kVelocity);
  EXPECT_EQ(s1.target_left, 5000);
  EXPECT_EQ(s1.target_right, 5000);
  EXPECT_EQ(s1.output_left, 5000);  // ramp of 2.0/s: at 0.5 after 250 ms
  run(link, 300ms, drive);
  const auto s2 = *link.latest_status();
  EXPECT_GT(s2.encoder_left, s1.encoder_left);  // the simulated wheels turn
  EXPECT_GT(s2.encoder_right, s1.encoder_right);
  EXPECT_EQ(s2.rx_crc_errors + s2.rx_framing_errors + s2.rx_invalid + s2.rx_oversize_errors, 0);
  EXPECT_EQ(s2.watchdog_trips, 0);

  link.stop();
  run(link, 400ms);
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kStopped);
  EXPECT_EQ(link.latest_status()->output_left, 0);
  emu->terminate();
  bool saw_velocity = false;
  for (const auto& e : emu->events()) {
    if (e["event"] == "command" && e["mode"] == "velocity") saw_velocity = true;
  }
  EXPECT_TRUE(saw_velocity);
}

TEST_F(MotorLinkTest, GarbageOverThePtyIsCountedAndNeverMovesAMotor) {
  auto emu = start_emulator();
  SerialPort port;
  port.open({.device = link_});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> noise(4096);
  for (auto& b : noise) b = static_cast<std::uint8_t>(byte(rng));
  port.write(noise);
  const std::vector<std::uint8_t> delimiter{0};
  port.write(delimiter);  // ends the noise's last partial frame
  // A drive frame with a broken CRC, and a frame cut short.
  motor::Message m;
  m.type = motor::MessageType::kDriveSides;
  m.sides = {9000, 9000};
  std::vector<std::uint8_t> frame(motor::kMaxWireSize);
  frame.resize(motor::encode_frame(m, frame.data(), frame.size()));
  std::vector<std::uint8_t> bad = frame;
  bad[bad.size() - 2] ^= 0x10;
  port.write(bad);
  std::vector<std::uint8_t> cut(frame.begin(), frame.begin() + 4);
  cut.push_back(0);
  port.write(cut);
  std::vector<std::uint8_t> huge(200, 0x33);
  huge.push_back(0);
  port.write(huge);

  motor::FrameParser parser;
  std::optional<motor::Status> last;
  std::array<std::uint8_t, 256> buf{};
  const auto end = std::chrono::steady_clock::now() + 500ms;
  while (std::chrono::steady_clock::now() < end) {
    const std::size_t n = port.read_some(buf, 20ms);
    for (std::size_t i = 0; i < n; ++i) {
      motor::Message in;
      if (parser.feed(buf[i], in) == motor::FrameParser::Result::kMessage) last = in.status;
    }
  }
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->mode, motor::Mode::kIdle);
  EXPECT_EQ(last->output_left, 0);
  EXPECT_EQ(last->output_right, 0);
  EXPECT_EQ(last->rx_ok, 0);
  EXPECT_GE(last->rx_crc_errors, 1);
  EXPECT_GE(last->rx_oversize_errors, 1);
  // Random bytes: about one 0x00 per 256, so most noise "frames" are oversize.
  EXPECT_GE(
      last->rx_framing_errors + last->rx_crc_errors + last->rx_invalid + last->rx_oversize_errors,
      10);
  emu->terminate();
  int rx_errors = 0;
  for (const auto& e : emu->events()) {
    EXPECT_NE(e["event"], "motors_moving");
    EXPECT_NE(e["event"], "command");
    if (e["event"] == "rx_error") ++rx_errors;
  }
  EXPECT_GE(rx_errors, 10);
}

TEST_F(MotorLinkTest, ReconnectsAfterTheTtyDisappearsAndReturns) {
  auto emu = start_emulator();
  MotorLinkOptions o = options();
  o.config = motor::Config{};
  o.config->max_speed_mmps = 150;  // so that the status shows the config is in force
  MotorLink link(o);
  const auto drive = [&] { link.set_command({0.3, 0.0}); };
  run(link, 400ms, drive);
  ASSERT_TRUE(link.link_up());
  EXPECT_EQ(link.stats().opens, 1u);
  EXPECT_EQ(link.latest_status()->config_generation, 1);
  EXPECT_EQ(link.latest_status()->target_left, 2500);  // clamped to 0.15 m/s of 0.6

  emu->terminate();  // the board goes away: pty closed, link removed
  emu.reset();
  run(link, 400ms, drive);
  EXPECT_FALSE(link.connected());
  EXPECT_FALSE(link.link_up());
  EXPECT_EQ(link.stats().disconnects, 1u);
  EXPECT_FALSE(link.stats().last_error.empty());

  auto emu2 = start_emulator();  // it comes back under the same name
  const auto received = link.stats().status_received;
  run(link, 700ms, drive);
  EXPECT_TRUE(link.connected());
  EXPECT_TRUE(link.link_up());
  EXPECT_EQ(link.stats().opens, 2u);
  EXPECT_GT(link.stats().status_received, received + 5);
  // The command was re-sent to the new board without the caller doing anything.
  ASSERT_TRUE(link.latest_status());
  EXPECT_EQ(link.latest_status()->mode, motor::Mode::kVelocity);
  // ...and so was the configuration: the new board has it too.
  EXPECT_EQ(link.latest_status()->config_generation, 1);
  EXPECT_EQ(link.latest_status()->target_left, 2500);
  const auto cmd = emu2->wait_for(
      [](const nlohmann::json& e) { return e["event"] == "command" && e["mode"] == "velocity"; },
      1s);
  EXPECT_TRUE(cmd.has_value());
}

TEST(MotorLinkOptions, OutOfRangeIsRefusedByName) {
  MotorLinkOptions o;
  o.serial.device = "/dev/null";
  o.command_lifetime = 0ms;  // would expire every command at once
  try {
    MotorLink link(o);
    FAIL() << "accepted command_lifetime 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("command_lifetime"), std::string::npos) << e.what();
  }
  o = MotorLinkOptions{};
  o.command_lifetime = 10s;
  EXPECT_THROW(MotorLink{o}, std::invalid_argument);
  o = MotorLinkOptions{};
  o.config = motor::Config{};
  o.config->watchdog_ms = 5000;  // above the 1 s bound
  EXPECT_THROW(MotorLink{o}, std::invalid_argument);
  MotorLink ok(MotorLinkOptions{});
  motor::Config c;
  c.invert_mask = 0x80;
  EXPECT_THROW(ok.set_config(c), std::invalid_argument);
}

}  // namespace
}  // namespace rb5
