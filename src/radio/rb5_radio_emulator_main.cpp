// rb5-radio-emulator: two emulated RN2903 modules (robot, base station) behind pseudo-terminals,
// joined by a simulated LoRa channel. Open the printed devices (or the --link-* symlinks) at
// 57600 baud as you would the real modules. Stops on SIGINT / SIGTERM and prints statistics.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "radio/rn2903_emulator_host.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rb5-radio-emulator: two emulated RN2903 LoRa modules joined by a simulated channel"};
  rb5::radio::ChannelConfig channel;
  rb5::radio::Rn2903EmulatorConfig module;
  std::string link_robot, link_base;
  app.add_option("--link-robot", link_robot, "symlink to create for the robot's module");
  app.add_option("--link-base", link_base, "symlink to create for the base station's module");
  app.add_option("--loss", channel.loss_probability, "frame loss probability 0..1")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--latency-ms", channel.latency_ms, "added after the time on air")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--distance-m", channel.distance_m, "robot to base station (RSSI/SNR model)")
      ->check(CLI::PositiveNumber);
  app.add_option("--path-loss-exponent", channel.path_loss_exponent, "2 free space .. 3.5 tunnels");
  app.add_option("--shadowing-db", channel.shadowing_sigma_db, "log-normal shadowing sigma");
  app.add_option("--seed", channel.seed, "random seed of loss and shadowing");
  app.add_option("--mac-pause-ms", module.mac_pause_ms, "what `mac pause` answers");
  std::string firmware = "1.0.5";
  app.add_option("--firmware", firmware,
                 "RN2903 firmware to emulate: 1.0.5, or 1.0.3 (no radio rxstop / get rssi)")
      ->check(CLI::IsMember({"1.0.3", "1.0.5"}));
  app.add_option("--reset-ms", module.reset_ms, "reboot time of `sys reset` (bytes are lost)")
      ->check(CLI::Range(0.0, 2000.0));
  CLI11_PARSE(app, argc, argv);
  module.version =
      firmware == "1.0.3" ? rb5::radio::kRn2903Firmware103 : rb5::radio::kRn2903Firmware105;

  try {
    rb5::radio::Rn2903EmulatorHost host(2, channel, module);
    if (!link_robot.empty()) host.create_link(0, link_robot);
    if (!link_base.empty()) host.create_link(1, link_base);
    std::printf("robot %s\nbase %s\n", host.slave_path(0).c_str(), host.slave_path(1).c_str());
    std::fflush(stdout);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    host.start();
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    host.stop();
    host.with_channel([](rb5::radio::SimulatedChannel& c) {
      const auto& s = c.stats();
      std::printf("channel: sent %d lost %d too_weak %d delivered %d\n", s.frames_sent,
                  s.frames_lost, s.frames_too_weak, s.frames_delivered);
    });
    for (int node = 0; node < 2; ++node)
      host.with_module(node, [&](rb5::radio::Rn2903Emulator& m) {
        const auto& s = m.stats();
        std::printf("%s: sent %d received %d missed %d mac_pause %d resets %d busy %d\n",
                    node == 0 ? "robot" : "base", s.frames_sent, s.frames_received, s.frames_missed,
                    s.mac_pause_commands, s.resets, s.busy_replies);
      });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rb5-radio-emulator: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
