#include "radio/rn2903_emulator.hpp"

#include <gtest/gtest.h>

#include "radio/airtime.hpp"
#include "radio/simulated_channel.hpp"

namespace rb5::radio {
namespace {

std::vector<std::string> say(Rn2903Emulator& m, const std::string& line, double now_ms,
                             std::optional<AirFrame>* tx = nullptr) {
  auto out = m.on_command(line, now_ms);
  if (tx) *tx = out.transmit;
  return out.lines;
}

using Lines = std::vector<std::string>;

TEST(Rn2903Emulator, AnswersLikeTheModule) {
  Rn2903Emulator m;
  EXPECT_EQ(say(m, "sys reset", 0), Lines{"RN2903 1.0.5 Nov 06 2018 10:45:27"});
  EXPECT_EQ(say(m, "sys get ver", 0), Lines{"RN2903 1.0.5 Nov 06 2018 10:45:27"});
  // Radio commands are busy until the LoRaWAN stack is paused.
  EXPECT_EQ(say(m, "radio tx 0102", 0), Lines{"busy"});
  EXPECT_EQ(say(m, "mac pause", 0), Lines{"4294967245"});
  EXPECT_EQ(say(m, "radio set sf sf7", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio set sf sf13", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set bw 250", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio set bw 200", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set freq 915000000", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio set freq 868100000", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set pwr 21", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set cr 4/9", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set sync 12", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio get sync", 0), Lines{"12"});
  EXPECT_EQ(say(m, "radio get sf", 0), Lines{"sf7"});
  EXPECT_EQ(say(m, "frobnicate", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio tx 0G", 0), Lines{"invalid_param"});
}

TEST(Rn2903Emulator, TransmitReportsAfterTheAirtime) {
  Rn2903Emulator m;
  say(m, "mac pause", 0);
  say(m, "radio set sf sf7", 0);
  std::optional<AirFrame> tx;
  EXPECT_EQ(say(m, "radio tx 00112233445566778899", 100.0, &tx), Lines{"ok"});
  ASSERT_TRUE(tx);
  LoraParams p;
  p.spreading_factor = 7;
  EXPECT_NEAR(tx->airtime_ms, airtime_ms(p, 10), 1e-9);
  EXPECT_EQ(say(m, "radio rx 0", 110.0), Lines{"busy"});  // still on air
  EXPECT_TRUE(m.update(100.0 + 41.0).empty());
  EXPECT_EQ(m.update(100.0 + 41.3), Lines{"radio_tx_ok"});
  m.fail_next_transmissions(1);
  EXPECT_EQ(say(m, "radio tx 00", 200.0, &tx), Lines{"ok"});
  EXPECT_FALSE(tx);
  EXPECT_EQ(m.update(300.0), Lines{"radio_err"});
}

TEST(Rn2903Emulator, ReceivesOnlyWhenListeningWithTheSameSettings) {
  Rn2903Emulator a, b;
  for (auto* m : {&a, &b}) {
    say(*m, "mac pause", 0);
    say(*m, "radio set sf sf7", 0);
  }
  std::optional<AirFrame> tx;
  say(a, "radio tx CAFE", 10.0, &tx);
  ASSERT_TRUE(tx);
  // b not listening: missed.
  EXPECT_TRUE(b.on_air_frame(*tx, -80, 9, 10.0 + tx->airtime_ms).empty());
  EXPECT_EQ(say(b, "radio rx 0", 50.0), Lines{"ok"});
  say(a, "radio tx BEEF", 60.0, &tx);
  EXPECT_EQ(b.on_air_frame(*tx, -80.4, 8.6, 60.0 + tx->airtime_ms), Lines{"radio_rx  BEEF"});
  EXPECT_EQ(say(b, "radio get snr", 100.0), Lines{"9"});
  EXPECT_EQ(say(b, "radio get rssi", 100.0), Lines{"-80"});
  // Other spreading factor: not heard.
  say(b, "radio set sf sf8", 100.0);
  say(b, "radio rx 0", 100.0);
  say(a, "radio tx 01", 200.0, &tx);
  EXPECT_TRUE(b.on_air_frame(*tx, -80, 9, 250.0).empty());
  EXPECT_EQ(say(b, "radio rxstop", 260.0), Lines{"ok"});
}

TEST(Rn2903Emulator, MacPauseRunsOutAndWatchdogEndsReceive) {
  Rn2903EmulatorConfig config;
  config.mac_pause_ms = 1000;
  Rn2903Emulator m(config);
  EXPECT_EQ(say(m, "mac pause", 0), Lines{"1000"});
  EXPECT_EQ(say(m, "radio set wdt 500", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio rx 0", 10), Lines{"ok"});
  EXPECT_TRUE(m.update(400).empty());
  EXPECT_EQ(m.update(511), Lines{"radio_err"});
  EXPECT_EQ(say(m, "radio tx 01", 1001), Lines{"busy"});  // the pause ran out
  EXPECT_EQ(m.stats().busy_replies, 1);
}

TEST(SimulatedChannel, SeededLossIsReproducibleAndNearTheRate) {
  ChannelConfig config;
  config.loss_probability = 0.3;
  config.seed = 42;
  auto run = [&] {
    SimulatedChannel c(config, 2);
    AirFrame f;
    f.params.spreading_factor = 7;
    f.airtime_ms = 41.216;
    for (int i = 0; i < 2000; ++i) {
      f.start_ms = i * 100.0;
      c.transmit(0, f);
    }
    return c.stats().frames_lost;
  };
  const int lost = run();
  EXPECT_EQ(lost, run());
  EXPECT_NEAR(lost / 2000.0, 0.3, 0.03);
}

TEST(SimulatedChannel, DeliversAfterAirtimePlusLatencyWithPathLossModel) {
  ChannelConfig config;
  config.latency_ms = 5;
  config.shadowing_sigma_db = 0;
  config.distance_m = 1000;
  SimulatedChannel c(config, 2);
  AirFrame f;
  f.params.tx_power_dbm = 14;
  f.start_ms = 100;
  f.airtime_ms = 41.216;
  c.transmit(1, f);
  EXPECT_TRUE(c.due(146.0).empty());
  const auto d = c.due(146.3);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].to_node, 0);
  // 14 dBm - (31.7 dB at 1 m + 27 dB/decade * 3 decades) = -98.7 dBm at 915 MHz.
  EXPECT_NEAR(d[0].rssi_dbm, -98.7, 0.1);
  // Far enough, an SF7 frame drops under the -7.5 dB demodulation floor.
  c.set_distance_m(20000);
  c.transmit(1, f);
  EXPECT_EQ(c.stats().frames_too_weak, 1);
}

}  // namespace
}  // namespace rb5::radio
