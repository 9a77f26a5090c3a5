// The driver against the emulator over real pseudo-terminals.
#include "radio/rn2903_driver.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "radio/rn2903_emulator_host.hpp"

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

LoraParams fast_lora() {
  LoraParams p;
  p.spreading_factor = 7;
  p.bandwidth_khz = 500;
  return p;
}

Rn2903DriverConfig fast_config() {
  Rn2903DriverConfig c;
  c.lora = fast_lora();
  c.reply_timeout = 150ms;
  c.reset_timeout = 300ms;
  return c;
}

TEST(Rn2903Driver, StartsConfiguresAndExchangesFrames) {
  Rn2903EmulatorHost host(2, ChannelConfig{});
  host.start();
  SerialPort a, b;
  a.open({host.slave_path(0), 57600});
  b.open({host.slave_path(1), 57600});
  Rn2903Driver da(a, fast_config()), db(b, fast_config());
  da.start();
  db.start();
  EXPECT_EQ(da.version(), "RN2903 1.0.5 Nov 06 2018 10:45:27");
  host.with_module(0, [](Rn2903Emulator& m) {
    EXPECT_EQ(m.params().spreading_factor, 7);
    EXPECT_EQ(m.params().bandwidth_khz, 500);
    EXPECT_EQ(m.params().frequency_hz, 915'000'000u);
    EXPECT_EQ(m.params().sync_word, 0x12);
  });
  EXPECT_FALSE(db.receive(20ms));  // arms rx 0; nothing on air yet
  const std::vector<std::uint8_t> payload{0xDE, 0xAD, 0xBE, 0xEF};
  EXPECT_EQ(da.transmit(payload), TxStatus::sent);
  const auto got = db.receive(500ms);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->bytes, payload);
  ASSERT_TRUE(got->rssi_dbm && got->snr_db);
  EXPECT_LT(*got->rssi_dbm, -30);
  // And back: the other one was listening while it sent nothing.
  EXPECT_FALSE(da.receive(20ms));
  EXPECT_EQ(db.transmit(payload), TxStatus::sent);
  EXPECT_TRUE(da.receive(500ms));
}

TEST(Rn2903Driver, RenewsMacPauseBeforeItRunsOut) {
  Rn2903EmulatorConfig module;
  module.mac_pause_ms = 200;  // the real module answers up to about 49 days
  Rn2903EmulatorHost host(2, ChannelConfig{}, module);
  host.start();
  SerialPort a, b;
  a.open({host.slave_path(0), 57600});
  b.open({host.slave_path(1), 57600});
  Rn2903Driver da(a, fast_config()), db(b, fast_config());
  da.start();
  db.start();
  int sent = 0, received = 0;
  const auto end = std::chrono::steady_clock::now() + 1200ms;
  while (std::chrono::steady_clock::now() < end) {
    if (da.transmit(std::vector<std::uint8_t>{1, 2, 3}) == TxStatus::sent) ++sent;
    if (db.receive(40ms)) ++received;
  }
  EXPECT_GT(sent, 10);
  EXPECT_EQ(da.stats().tx_failures, 0);
  EXPECT_EQ(da.stats().busy_replies, 0);
  EXPECT_GE(da.stats().mac_pauses, 5);  // 1.2 s / (200 ms * 0.5)
  host.with_module(0, [](Rn2903Emulator& m) { EXPECT_EQ(m.stats().busy_replies, 0); });
  EXPECT_GT(received, 0);
}

TEST(Rn2903Driver, ResetsTheModuleAfterRepeatedFailures) {
  Rn2903EmulatorHost host(1, ChannelConfig{});
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  d.start();
  host.with_module(0, [](Rn2903Emulator& m) { m.fail_next_transmissions(3); });
  const std::vector<std::uint8_t> payload{0x42};
  EXPECT_EQ(d.transmit(payload), TxStatus::radio_err);
  EXPECT_EQ(d.transmit(payload), TxStatus::radio_err);
  EXPECT_EQ(d.stats().resets, 0);
  EXPECT_EQ(d.transmit(payload), TxStatus::radio_err);  // third in a row: reset + configure
  EXPECT_EQ(d.stats().resets, 1);
  host.with_module(0, [](Rn2903Emulator& m) {
    EXPECT_EQ(m.stats().resets, 2);             // start() and the recovery
    EXPECT_EQ(m.params().spreading_factor, 7);  // configured again after the reset
  });
  EXPECT_EQ(d.transmit(payload), TxStatus::sent);
}

TEST(Rn2903Driver, SilentModuleFailsWithAClearMessageAndRecoversLater) {
  Rn2903EmulatorHost host(1, ChannelConfig{});
  host.with_module(0, [](Rn2903Emulator& m) { m.set_mute(true); });
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  try {
    d.start();
    FAIL() << "a silent module was accepted";
  } catch (const Rn2903Error& e) {
    EXPECT_NE(std::string(e.what()).find("sys reset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(host.slave_path(0)), std::string::npos) << e.what();
  }
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>{1}), TxStatus::not_ready);
  host.with_module(0, [](Rn2903Emulator& m) { m.set_mute(false); });  // power cycle
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>{1}), TxStatus::sent);
}

TEST(Rn2903Driver, RefusesAModuleThatIsNotAnRn2903) {
  Rn2903EmulatorConfig module;
  module.version = "RN2483 1.0.5 Oct 31 2018 15:06:52";  // the EU868 sibling
  Rn2903EmulatorHost host(1, ChannelConfig{}, module);
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  try {
    d.start();
    FAIL() << "an RN2483 was accepted";
  } catch (const Rn2903Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an RN2903"), std::string::npos) << e.what();
  }
}

TEST(Rn2903Driver, RefusesBadSettingsAndOversizedFrames) {
  Rn2903DriverConfig c = fast_config();
  c.lora.spreading_factor = 6;
  SerialPort unused;
  EXPECT_THROW(Rn2903Driver(unused, c), Rn2903Error);
  Rn2903EmulatorHost host(1, ChannelConfig{});
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  d.start();
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>(256, 0)), TxStatus::invalid_param);
}

}  // namespace
}  // namespace rb5::radio
