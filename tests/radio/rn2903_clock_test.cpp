// The RN2903 driver and the emulator host on a simulated clock (issue 12: the robot program runs
// its radios on the simulation's clock): a frame takes its time on air on that clock, the wall
// only a fraction of it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "common/clock.hpp"
#include "radio/airtime.hpp"
#include "radio/rn2903_driver.hpp"
#include "radio/rn2903_emulator_host.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

/// Moves `clock` at `factor` times the wall until destroyed.
class Pacer {
 public:
  Pacer(ManualClock& clock, double factor) : clock_(clock) {
    thread_ = std::thread([this, factor] {
      const auto wall0 = std::chrono::steady_clock::now();
      const auto sim0 = clock_.now();
      while (running_) {
        const auto wall = std::chrono::steady_clock::now() - wall0;
        clock_.set(sim0 + std::chrono::duration_cast<Clock::duration>(wall * factor));
        std::this_thread::sleep_for(200us);
      }
    });
  }
  ~Pacer() {
    running_ = false;
    thread_.join();
  }

 private:
  ManualClock& clock_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

TEST(Rn2903Clock, AFrameTakesItsAirtimeOnTheSimulatedClock) {
  ManualClock clock;
  Rn2903EmulatorConfig module;
  module.reset_ms = 250;
  Rn2903EmulatorHost host(2, ChannelConfig{}, module, clock);
  host.start();
  Rn2903DriverConfig config;
  config.lora.spreading_factor = 10;  // a long frame: about 0.37 s for 40 bytes
  // Generous in simulated time: a loaded machine's thread switches are 10x longer here.
  config.reply_timeout = 2000ms;
  config.reset_timeout = 3000ms;
  SerialPort a, b;
  a.open({host.slave_path(0), 57600});
  b.open({host.slave_path(1), 57600});
  Pacer pacer(clock, 10.0);
  Rn2903Driver robot(a, config, clock), base(b, config, clock);
  robot.start();
  base.start();
  EXPECT_FALSE(base.receive(0ms));  // listening from now on
  const std::vector<std::uint8_t> payload(40, 0x5A);
  const double airtime = airtime_ms(config.lora, payload.size());
  ASSERT_GT(airtime, 300.0);
  const auto sim0 = clock.now();
  const auto wall0 = std::chrono::steady_clock::now();
  ASSERT_EQ(robot.transmit(payload), TxStatus::sent);
  const double sim_ms = std::chrono::duration<double, std::milli>(clock.now() - sim0).count();
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("airtime %.0f ms: %.0f ms simulated, %.0f ms wall\n", airtime, sim_ms, wall_ms);
  EXPECT_GE(sim_ms, airtime);
  // On the wall clock the emulator would have taken the whole airtime of wall time.
  EXPECT_LT(wall_ms, airtime / 2);
  std::optional<ReceivedFrame> got;
  for (int i = 0; i < 200 && !got; ++i) got = base.receive(50ms);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->bytes, payload);
}

}  // namespace
}  // namespace rb5::radio
