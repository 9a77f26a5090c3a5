// The driver against the emulator over real pseudo-terminals, on both firmware versions in the
// field (1.0.3: no `radio rxstop`, no `radio get rssi`; 1.0.5).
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
  c.reset_timeout = 600ms;  // the emulated reboot takes 250 ms (60 ms in the firmware tests)
  c.tx_margin = 100ms;
  c.legacy_rx_watchdog_ms = 100;
  return c;
}

/// An emulated module that reboots in 60 ms (the real one takes 200-300), to keep tests short.
Rn2903EmulatorConfig quick_module(const char* version = kRn2903Firmware105) {
  Rn2903EmulatorConfig m;
  m.version = version;
  m.reset_ms = 60;
  return m;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The message of the Rn2903Error that `fn` throws ("" if none).
template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const Rn2903Error& e) {
    return e.what();
  }
  return "";
}

class Rn2903DriverOnFirmware : public ::testing::TestWithParam<const char*> {
 protected:
  Rn2903EmulatorConfig module() const { return quick_module(GetParam()); }
  bool old_firmware() const { return std::string(GetParam()) == kRn2903Firmware103; }
};

TEST_P(Rn2903DriverOnFirmware, StartsConfiguresAndExchangesFrames) {
  Rn2903EmulatorHost host(2, ChannelConfig{}, module());
  host.start();
  SerialPort a, b;
  a.open({host.slave_path(0), 57600});
  b.open({host.slave_path(1), 57600});
  Rn2903Driver da(a, fast_config()), db(b, fast_config());
  da.start();
  db.start();
  EXPECT_EQ(da.version(), GetParam());
  EXPECT_EQ(da.has_rxstop(), !old_firmware());
  host.with_module(0, [&](Rn2903Emulator& m) {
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
  ASSERT_TRUE(got->snr_db);
  if (old_firmware()) {
    EXPECT_FALSE(got->rssi_dbm);  // no `radio get rssi` to ask
  } else {
    ASSERT_TRUE(got->rssi_dbm);
    EXPECT_LT(*got->rssi_dbm, -30);
  }
  // And back: the other one was listening while it sent nothing; on 1.0.3 its transmission
  // waits for the watchdog to end that receive.
  EXPECT_FALSE(da.receive(20ms));
  EXPECT_EQ(db.transmit(payload), TxStatus::sent);
  EXPECT_TRUE(da.receive(800ms));
  EXPECT_EQ(da.transmit(payload), TxStatus::sent);
  EXPECT_EQ(da.stats().tx_failures + db.stats().tx_failures, 0);
  EXPECT_EQ(da.stats().unexpected_lines + db.stats().unexpected_lines, 0);
  host.with_module(0, [](Rn2903Emulator& m) { EXPECT_EQ(m.stats().invalid_param_replies, 1); });
}

TEST_P(Rn2903DriverOnFirmware, PausesTheMacOncePerReset) {
  Rn2903EmulatorConfig m = module();
  m.mac_pause_ms = 200;  // a flag on the real module: the number does not run out
  Rn2903EmulatorHost host(2, ChannelConfig{}, m);
  host.start();
  SerialPort a, b;
  a.open({host.slave_path(0), 57600});
  b.open({host.slave_path(1), 57600});
  Rn2903Driver da(a, fast_config()), db(b, fast_config());
  da.start();
  db.start();
  // Transmissions over more than twice the 200 ms the module named, counted, not timed: a
  // loaded machine makes the loop slower, never shorter (the guard only stops a hang).
  int attempts = 0, sent = 0, received = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto guard = t0 + 20s;
  while ((attempts < 5 || std::chrono::steady_clock::now() - t0 < 450ms) &&
         std::chrono::steady_clock::now() < guard) {
    ++attempts;
    if (da.transmit(std::vector<std::uint8_t>{1, 2, 3}) == TxStatus::sent) ++sent;
    if (db.receive(40ms)) ++received;
  }
  EXPECT_EQ(sent, attempts);  // the pause "ran out" after 200 ms on the old emulator
  EXPECT_EQ(da.stats().tx_failures, 0);
  EXPECT_EQ(da.stats().busy_replies, 0);
  EXPECT_EQ(da.stats().mac_pauses, 1);
  host.with_module(0, [](Rn2903Emulator& mod) { EXPECT_EQ(mod.stats().busy_replies, 0); });
  EXPECT_GT(received, 0);
}

TEST_P(Rn2903DriverOnFirmware, ResetsTheModuleAfterRepeatedFailures) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, module());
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

TEST_P(Rn2903DriverOnFirmware, StrayAsynchronousAndLateLinesAreNeverTakenAsReplies) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, module());
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  d.start();
  const std::vector<std::uint8_t> payload{0x42};
  // Lines that arrive while the driver neither sends nor listens: a radio_tx_ok it gave up on,
  // a receive's radio_err, a late frame, a late reply to a command that timed out.
  host.with_module(0, [](Rn2903Emulator& m) {
    m.inject_line("radio_tx_ok");
    m.inject_line("radio_err");
    m.inject_line("radio_rx  CAFE");
    m.inject_line("ok");
  });
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(d.transmit(payload), TxStatus::sent);
  EXPECT_EQ(d.transmit(payload), TxStatus::sent);
  EXPECT_EQ(d.stats().stray_async_lines, 2);
  EXPECT_EQ(d.stats().unexpected_lines, 1);
  // The late frame is kept.
  const auto frame = d.receive(100ms);
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->bytes, (std::vector<std::uint8_t>{0xCA, 0xFE}));
  // A stray radio_rx before a transmission is a frame, not the transmission's result.
  host.with_module(0, [](Rn2903Emulator& m) { m.inject_line("radio_rx  01"); });
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(d.transmit(payload), TxStatus::sent);
  EXPECT_EQ(d.stats().tx_failures, 0);
}

TEST_P(Rn2903DriverOnFirmware, WakesAModuleWithJunkInItsCommandBuffer) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, module());
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  // Half a command from before (a crashed program, noise on the line): "sys reset" joins it.
  const std::string junk = "radio tx 0";
  a.write(std::span(reinterpret_cast<const std::uint8_t*>(junk.data()), junk.size()));
  std::this_thread::sleep_for(20ms);
  Rn2903Driver d(a, fast_config());
  d.start();
  EXPECT_EQ(d.stats().wake_retries, 0);
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>{1}), TxStatus::sent);
}

TEST_P(Rn2903DriverOnFirmware, TakesABannerWithNoiseBeforeIt) {
  Rn2903EmulatorConfig m = module();
  m.banner_noise = std::string(1, '\xFF');  // UART noise as the module comes up
  Rn2903EmulatorHost host(1, ChannelConfig{}, m);
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  d.start();
  EXPECT_EQ(d.version(), GetParam());
}

std::string firmware_name(const ::testing::TestParamInfo<const char*>& param) {
  return std::string(param.param) == kRn2903Firmware103 ? "v1_0_3" : "v1_0_5";
}
INSTANTIATE_TEST_SUITE_P(Firmware, Rn2903DriverOnFirmware,
                         ::testing::Values(kRn2903Firmware103, kRn2903Firmware105), firmware_name);

TEST(Rn2903Driver, RetriesTheResetOnceAndSaysWhatHappened) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, quick_module());
  host.with_module(0, [](Rn2903Emulator& m) { m.drop_next_banners(1); });
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903DriverConfig quick = fast_config();
  quick.reset_timeout = 200ms;
  Rn2903Driver d(a, quick);
  d.start();
  EXPECT_EQ(d.stats().wake_retries, 1);
  host.with_module(0, [](Rn2903Emulator& m) { m.drop_next_banners(2); });
  Rn2903Driver d2(a, quick);
  const std::string error = error_of([&] { d2.start(); });
  EXPECT_TRUE(contains(error, "tried twice")) << error;
  EXPECT_TRUE(contains(error, "no banner within 200 ms after 'sys reset'")) << error;
  EXPECT_TRUE(contains(error, "wake-up answered")) << error;
  EXPECT_EQ(d2.stats().wake_retries, 1);
}

TEST(Rn2903Driver, SilentModuleFailsWithAClearMessageAndRecoversLater) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, quick_module());
  host.with_module(0, [](Rn2903Emulator& m) { m.set_mute(true); });
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903DriverConfig quick = fast_config();
  quick.reset_timeout = 200ms;
  Rn2903Driver d(a, quick);
  const std::string error = error_of([&] { d.start(); });
  EXPECT_TRUE(contains(error, "sys reset")) << error;
  EXPECT_TRUE(contains(error, host.slave_path(0))) << error;
  EXPECT_TRUE(contains(error, "57600 baud")) << error;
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
  const std::string error = error_of([&] { d.start(); });
  EXPECT_TRUE(contains(error, "not an RN2903")) << error;
}

TEST(Rn2903Driver, RefusesUs915SettingsOnAnAs923Module) {
  Rn2903EmulatorConfig module = quick_module("RN2903 AS923 1.0.6 Jul 02 2019 14:29:44");
  Rn2903EmulatorHost host(1, ChannelConfig{}, module);
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  const std::string error = error_of([&] { d.start(); });
  EXPECT_TRUE(contains(error, "AS923 band plan")) << error;
  EXPECT_TRUE(contains(error, "US915 (915000000 Hz)")) << error;
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>{1}), TxStatus::not_ready);
}

TEST(Rn2903Driver, RefusesAPortAtAnotherBaudRate) {
  Rn2903EmulatorHost host(1, ChannelConfig{}, quick_module());
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 115200});  // SerialOptions' default; a pty would not notice
  Rn2903Driver d(a, fast_config());
  const std::string error = error_of([&] { d.start(); });
  EXPECT_TRUE(contains(error, "115200 baud")) << error;
  EXPECT_TRUE(contains(error, "57600 8N1 only")) << error;
  host.with_module(0, [](Rn2903Emulator& m) { EXPECT_EQ(m.stats().resets, 0); });
}

TEST(Rn2903Driver, RefusesBadSettingsAndOversizedFrames) {
  SerialPort unused;
  Rn2903DriverConfig c = fast_config();
  c.lora.spreading_factor = 6;
  EXPECT_THROW(Rn2903Driver(unused, c), Rn2903Error);
  // `radio set pwr` takes 2..17 and 20.
  for (int pwr : {18, 19}) {
    c = fast_config();
    c.lora.tx_power_dbm = pwr;
    const std::string error = error_of([&] { Rn2903Driver(unused, c); });
    EXPECT_TRUE(contains(error, "2..17 or 20 dBm")) << pwr << ": " << error;
  }
  for (int pwr : {2, 17, 20}) {
    c = fast_config();
    c.lora.tx_power_dbm = pwr;
    EXPECT_NO_THROW(Rn2903Driver(unused, c)) << pwr;
  }
  c = fast_config();
  c.watchdog_ms = 10;  // would cut a 255-byte frame (about 100 ms at SF7/500)
  EXPECT_TRUE(contains(error_of([&] { Rn2903Driver(unused, c); }), "watchdog_ms 10"));
  c = fast_config();
  c.legacy_rx_watchdog_ms = 10;
  EXPECT_TRUE(contains(error_of([&] { Rn2903Driver(unused, c); }), "outside 50..60000"));
  Rn2903EmulatorHost host(1, ChannelConfig{}, quick_module());
  host.start();
  SerialPort a;
  a.open({host.slave_path(0), 57600});
  Rn2903Driver d(a, fast_config());
  d.start();
  EXPECT_EQ(d.transmit(std::vector<std::uint8_t>(256, 0)), TxStatus::invalid_param);
}

}  // namespace
}  // namespace rb5::radio
