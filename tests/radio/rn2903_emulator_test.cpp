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

// The module after its reboot: `sys reset` answers with the banner once it is up.
Rn2903Emulator booted(Rn2903EmulatorConfig config = {}) {
  Rn2903Emulator m(config);
  say(m, "sys reset", 0);
  m.update(config.reset_ms);
  return m;
}

TEST(Rn2903Emulator, AnswersLikeTheModule) {
  Rn2903Emulator m;
  EXPECT_TRUE(say(m, "sys reset", 0).empty());
  EXPECT_EQ(m.update(250), Lines{"RN2903 1.0.5 Nov 06 2018 10:45:27"});
  EXPECT_EQ(say(m, "sys get ver", 250), Lines{"RN2903 1.0.5 Nov 06 2018 10:45:27"});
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
  // Parser_RadioSetOutputPwr: 2..17 and 20; 18 and 19 are refused.
  EXPECT_EQ(say(m, "radio set pwr 17", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio set pwr 18", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set pwr 19", 0), Lines{"invalid_param"});
  EXPECT_EQ(say(m, "radio set pwr 20", 0), Lines{"ok"});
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

TEST(Rn2903Emulator, MacPauseIsAFlagThatDoesNotRunOutAndWatchdogEndsReceive) {
  Rn2903EmulatorConfig config;
  config.mac_pause_ms = 1000;
  Rn2903Emulator m(config);
  EXPECT_EQ(say(m, "mac pause", 0), Lines{"1000"});
  EXPECT_EQ(say(m, "radio set sf sf7", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio set wdt 500", 0), Lines{"ok"});
  EXPECT_EQ(say(m, "radio rx 0", 10), Lines{"ok"});
  EXPECT_TRUE(m.update(400).empty());
  EXPECT_EQ(m.update(511), Lines{"radio_err"});
  // LORAWAN_Pause sets a flag: long after the number it answered, the radio is still ours.
  EXPECT_EQ(say(m, "radio tx 01", 5000), Lines{"ok"});
  EXPECT_EQ(m.update(5400), Lines{"radio_tx_ok"});
  EXPECT_EQ(say(m, "mac resume", 5400), Lines{"ok"});
  EXPECT_EQ(say(m, "radio tx 01", 5400), Lines{"busy"});
  EXPECT_EQ(m.stats().busy_replies, 1);
}

TEST(Rn2903Emulator, ResetTakesTimeAndDropsBytesSentMeanwhile) {
  Rn2903Emulator m;
  say(m, "mac pause", 0);
  say(m, "radio set sf sf7", 0);
  EXPECT_TRUE(m.on_bytes("sys reset\r\n", 0).lines.empty());
  EXPECT_TRUE(m.rebooting());
  EXPECT_TRUE(m.on_bytes("sys get ver\r\n", 100).lines.empty());  // lost, not queued
  EXPECT_EQ(m.stats().dropped_bytes, 13);
  EXPECT_TRUE(m.update(249).empty());
  EXPECT_EQ(m.update(251), Lines{kRn2903Firmware105});
  EXPECT_EQ(m.on_bytes("sys get ver\r\n", 260).lines, Lines{kRn2903Firmware105});
  EXPECT_EQ(m.params().spreading_factor, 12);            // the defaults are back
  EXPECT_EQ(say(m, "radio tx 01", 260), Lines{"busy"});  // and the pause is gone
  Rn2903EmulatorConfig bad;
  bad.reset_ms = -1.0;
  EXPECT_THROW(Rn2903Emulator{bad}, std::invalid_argument);
}

TEST(Rn2903Emulator, ABreakDropsTheJunkInTheCommandBuffer) {
  Rn2903Emulator m = booted();
  // Junk left in the buffer joins the next command.
  EXPECT_TRUE(m.on_bytes("radio tx 0", 300).lines.empty());
  EXPECT_EQ(m.on_bytes("sys get ver\r\n", 300).lines, Lines{"invalid_param"});
  // 0x00 (break) and 0x55 (auto-baud) clear it; the "\r\n" then ends an empty command.
  EXPECT_TRUE(m.on_bytes("radio tx 0", 300).lines.empty());
  EXPECT_EQ(m.on_bytes(std::string("\0\x55\r\n", 4), 300).lines, Lines{"invalid_param"});
  EXPECT_EQ(m.on_bytes("sys get ver\r\n", 300).lines, Lines{kRn2903Firmware105});
}

TEST(Rn2903Emulator, Firmware103HasNoRxstopAndNoGetRssi) {
  Rn2903EmulatorConfig config;
  config.version = kRn2903Firmware103;
  Rn2903Emulator old_fw = booted(config);
  Rn2903Emulator new_fw = booted();
  EXPECT_FALSE(old_fw.has_rxstop());
  EXPECT_TRUE(new_fw.has_rxstop());
  for (auto* m : {&old_fw, &new_fw}) {
    say(*m, "mac pause", 300);
    say(*m, "radio set wdt 100", 300);
    EXPECT_EQ(say(*m, "radio rx 0", 300), Lines{"ok"});
  }
  EXPECT_EQ(say(old_fw, "radio rxstop", 310), Lines{"invalid_param"});
  EXPECT_TRUE(old_fw.listening());  // still listening: only the watchdog ends it
  EXPECT_EQ(say(old_fw, "radio tx 01", 310), Lines{"busy"});
  EXPECT_EQ(old_fw.update(401), Lines{"radio_err"});
  EXPECT_EQ(say(old_fw, "radio get rssi", 401), Lines{"invalid_param"});
  EXPECT_EQ(say(old_fw, "radio get snr", 401), Lines{"-128"});
  EXPECT_EQ(say(new_fw, "radio rxstop", 310), Lines{"ok"});
  EXPECT_EQ(say(new_fw, "radio get rssi", 310), Lines{"-128"});
}

TEST(Rn2903Emulator, SettingsTakeEffectAtTheNextTxOrRx) {
  Rn2903Emulator a, b;
  for (auto* m : {&a, &b}) {
    say(*m, "mac pause", 0);
    say(*m, "radio set sf sf7", 0);
  }
  EXPECT_EQ(say(b, "radio rx 0", 10), Lines{"ok"});
  // Stored at once, written to the radio only by the next rx / tx (RADIO_WriteConfiguration).
  EXPECT_EQ(say(b, "radio set sf sf8", 11), Lines{"ok"});
  EXPECT_EQ(say(b, "radio get sf", 11), Lines{"sf8"});
  std::optional<AirFrame> tx;
  say(a, "radio tx BEEF", 20, &tx);
  ASSERT_TRUE(tx);
  EXPECT_EQ(b.on_air_frame(*tx, -80, 9, 20 + tx->airtime_ms), Lines{"radio_rx  BEEF"});
  EXPECT_EQ(say(b, "radio rx 0", 100), Lines{"ok"});  // now at sf8: a's sf7 is not heard
  say(a, "radio tx CAFE", 110, &tx);
  EXPECT_TRUE(b.on_air_frame(*tx, -80, 9, 110 + tx->airtime_ms).empty());
}

TEST(Rn2903Emulator, ReceiverWithCrcOnAnswersRadioErrToAFrameWithoutCrc) {
  Rn2903Emulator a, b;
  for (auto* m : {&a, &b}) {
    say(*m, "mac pause", 0);
    say(*m, "radio set sf sf7", 0);
  }
  say(a, "radio set crc off", 0);
  say(b, "radio rx 0", 5);
  std::optional<AirFrame> tx;
  say(a, "radio tx BEEF", 10, &tx);
  ASSERT_TRUE(tx);
  EXPECT_FALSE(tx->crc_on);
  EXPECT_EQ(b.on_air_frame(*tx, -80, 9, 10 + tx->airtime_ms), Lines{"radio_err"});
  EXPECT_FALSE(b.listening());
  EXPECT_EQ(b.stats().crc_errors, 1);
  // With crc off the receiver takes frames with or without one (RADIO_RxDone).
  say(b, "radio set crc off", 100);
  say(b, "radio rx 0", 100);
  say(a, "radio set crc on", 100);
  say(a, "radio tx CAFE", 110, &tx);
  EXPECT_EQ(b.on_air_frame(*tx, -80, 9, 110 + tx->airtime_ms), Lines{"radio_rx  CAFE"});
}

TEST(Rn2903Emulator, RssiIsAnInt8ThatWrapsBelowMinus128) {
  Rn2903Emulator a, b;
  for (auto* m : {&a, &b}) {
    say(*m, "mac pause", 0);
    say(*m, "radio set sf sf12", 0);
  }
  say(b, "radio rx 0", 5);
  std::optional<AirFrame> tx;
  say(a, "radio tx BEEF", 10, &tx);
  ASSERT_TRUE(tx);
  b.on_air_frame(*tx, -135.2, -12, 10 + tx->airtime_ms);
  EXPECT_EQ(say(b, "radio get rssi", 2000), Lines{"121"});  // -135 as an int8
  EXPECT_EQ(say(b, "radio get snr", 2000), Lines{"-12"});
}

TEST(Rn2903Emulator, WatchdogShorterThanTheAirtimeCutsTheTransmission) {
  Rn2903Emulator m;
  say(m, "mac pause", 0);
  say(m, "radio set sf sf7", 0);
  say(m, "radio set wdt 20", 0);
  EXPECT_EQ(say(m, "radio tx 00112233445566778899", 0), Lines{"ok"});  // 41 ms on air
  EXPECT_TRUE(m.update(19).empty());
  EXPECT_EQ(m.update(20.5), Lines{"radio_err"});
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
