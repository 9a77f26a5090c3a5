// The station over LoRa: `radio: rn2903` on an emulated base module, the robot on another,
// joined by the simulated channel (SF7 / 500 kHz to keep it short): the robot joins, the page's
// take-over and drive reach it at the LoRa drive rate, and the e-stop latches.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "radio/rn2903_driver.hpp"
#include "radio/rn2903_emulator_host.hpp"
#include "station_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;
using radio::testing::wait_until;

TEST(StationLora, JoinTakeOverDriveAndEstopOverTheEmulatedRn2903) {
  radio::Rn2903EmulatorHost host(2, radio::ChannelConfig{});
  host.start();
  radio::LoraParams lora;
  lora.bandwidth_khz = 500;
  SerialPort robot_port;
  robot_port.open({host.slave_path(0), radio::kRn2903Baud});
  radio::Rn2903DriverConfig driver_config;
  driver_config.lora = lora;
  radio::Rn2903Driver robot_radio(robot_port, driver_config);
  robot_radio.start();
  radio::RobotLinkConfig link;
  link.robot_id = 1;
  link.lora = radio::LoraAirtime{lora, radio::TxPolicy{}};
  link.telemetry_interval_s = 0.5;
  link.security.join_interval_s = 0.3;
  radio::testing::RobotSide robot(robot_radio, radio::testing::test_key(), link,
                                  radio::testing::SteadyClock::now());
  robot.start();
  StationFixture f({1, false, "", host.slave_path(1)});
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 10s));

  WsClient ws(f.port(), f.login(kAlice));
  ASSERT_EQ(ws.status(), 101);
  const auto hello = nlohmann::json::parse(*ws.next());
  EXPECT_EQ(hello["link"]["radio"], "lora");
  // SF7/500: a drive frame is 10.3 ms on air, 20 % of the channel: one per 51.5 ms.
  EXPECT_NEAR(hello["link"]["drive_rate_hz"].get<double>(), 19.4, 0.1);
  ws.send_text(R"({"type":"take_over","robot":1})");
  ASSERT_TRUE(wait_until(
      [&] {
        const double now_ms = std::chrono::duration<double, std::milli>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
        ws.send_text(R"({"type":"drive","robot":1,"turn":0,"forward":40,"t":)" +
                     std::to_string(now_ms) + "}");
        std::this_thread::sleep_for(50ms);
        return robot.snapshot().output.command.linear_mps > 0.0;
      },
      8s));
  EXPECT_DOUBLE_EQ(robot.snapshot().output.command.linear_mps, 0.2);
  // The first drive message to the first drive frame on air, over the LoRa driver.
  const auto latency = f.logged("drive_on_air", "from_input_ms");
  ASSERT_FALSE(latency.empty());
  EXPECT_GT(latency.front(), 0.0);
  EXPECT_LT(latency.front(), 1000.0);
  std::printf("drive message -> drive frame on air (emulated LoRa SF7/500): %.1f ms\n",
              latency.front());
  ws.send_text(R"({"type":"estop"})");
  EXPECT_TRUE(wait_until([&] { return robot.snapshot().output.estop_latched; }, 5s));
  robot.stop();
}

}  // namespace
}  // namespace rb5::station::testing
