// rb5-motor-emulator: the Teensy firmware core on the host, behind a pseudo-terminal. Opens the
// pty, prints its path (and makes --link point to it), then runs the core at its control tick
// against a simulated plant, printing one JSON object per line on stdout for each event.
#include <CLI/CLI.hpp>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/motor_controller.hpp"
#include "emulator/motor_plant.hpp"
#include "serial/pseudo_terminal.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

void emit(const nlohmann::json& j) {
  std::cout << j.dump() << '\n' << std::flush;
}

nlohmann::json to_json(const rb5::motor::Event& e) {
  using rb5::motor::Event;
  nlohmann::json j;
  j["t_ms"] = e.time_ms;
  switch (e.type) {
    case Event::Type::kCommand:
      j["event"] = "command";
      j["mode"] = rb5::motor::to_string(e.mode);
      j["seq"] = e.seq;
      j["target_left"] = e.target.left;
      j["target_right"] = e.target.right;
      break;
    case Event::Type::kWatchdogStop:
      j["event"] = "watchdog_stop";
      j["ms_since_last_valid"] = e.ms_since_last_valid;
      break;
    case Event::Type::kRxError:
      j["event"] = "rx_error";
      j["error"] = rb5::motor::to_string(e.error);
      j["errors"] = e.error_count;
      break;
    case Event::Type::kConfig:
      j["event"] = "config";
      j["seq"] = e.seq;
      break;
    case Event::Type::kConfigRejected:
      j["event"] = "config_rejected";
      j["seq"] = e.seq;
      j["reason"] = rb5::motor::to_string(e.reject);
      break;
    case Event::Type::kDriveUnconfigured:
      j["event"] = "drive_unconfigured";
      j["seq"] = e.seq;
      break;
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rb5-motor-emulator: the Teensy 4.0 motor firmware core behind a pseudo-terminal"};
  std::string link;
  int tick_ms = 10;
  double exit_after_s = 0.0;
  double reboot_at_s = 0.0;
  rb5::motor::PlantConfig plant_config;
  app.add_option("--link", link,
                 "Create this symlink to the pty (an old pty link there is replaced; a file or "
                 "anything else is refused)");
  app.add_option("--tick-ms", tick_ms, "Control tick [ms]")->check(CLI::Range(1, 100));
  app.add_option("--exit-after-s", exit_after_s,
                 "Exit after this many seconds (0: run until "
                 "SIGINT/SIGTERM)");
  app.add_option("--reboot-at-s", reboot_at_s,
                 "Reset the board once after this many seconds, keeping the pty open (a Teensy "
                 "on the UART that resets unnoticed; 0: never)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--battery-v", plant_config.battery_v, "Simulated battery voltage [V]");
  app.add_option("--counts-per-m", plant_config.counts_per_m, "Encoder counts per metre");
  app.add_flag("--stall-left", plant_config.stall_left, "Block the left wheels");
  app.add_flag("--stall-right", plant_config.stall_right, "Block the right wheels");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);

  try {
    rb5::PseudoTerminal pty;
    if (!link.empty()) pty.create_link(link);
    std::optional<rb5::motor::MotorController> core;
    core.emplace();
    rb5::motor::MotorPlant plant(plant_config);
    emit({{"event", "ready"},
          {"pty", pty.slave_path()},
          {"link", link},
          {"tick_ms", tick_ms},
          {"watchdog_ms", core->config().watchdog_ms},
          {"status_period_ms", core->config().status_period_ms}});

    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto tick = std::chrono::milliseconds(tick_ms);
    auto next_tick = start + tick;
    auto boot = start;  // millis() restarts at a reset, and so do the encoder counts
    bool rebooted = false;
    std::int32_t encoder_left_at_boot = 0;
    std::int32_t encoder_right_at_boot = 0;
    const auto now_ms = [&] {
      return static_cast<std::uint32_t>(
          std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - boot).count());
    };
    std::array<std::uint8_t, 256> buffer{};
    bool moving = false;
    while (!g_stop) {
      if (exit_after_s > 0.0 &&
          Clock::now() - start > std::chrono::duration<double>(exit_after_s)) {
        break;
      }
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - Clock::now());
      const std::size_t n = pty.read_master(buffer, wait.count() > 0 ? wait : tick * 0);
      if (n > 0) core->receive(buffer.data(), n, now_ms());
      if (Clock::now() < next_tick) continue;
      next_tick += tick;
      if (reboot_at_s > 0.0 && !rebooted &&
          Clock::now() - start > std::chrono::duration<double>(reboot_at_s)) {
        // Boot defaults, counters at zero, no command; the pty (the UART) stays open.
        rebooted = true;
        boot = Clock::now();
        encoder_left_at_boot = plant.encoder_left();
        encoder_right_at_boot = plant.encoder_right();
        core.emplace();
        emit({{"event", "reboot"}, {"t_ms", now_ms()}});
      }

      plant.update(core->outputs().duty, std::chrono::duration<double>(tick).count());
      rb5::motor::BoardInputs in;
      in.now_ms = now_ms();
      in.encoder_left = plant.encoder_left() - encoder_left_at_boot;
      in.encoder_right = plant.encoder_right() - encoder_right_at_boot;
      in.battery_mv = plant.battery_mv();
      core->step(in);

      std::size_t tx = 0;
      while ((tx = core->read_tx(buffer.data(), buffer.size())) > 0) {
        pty.write_master({buffer.data(), tx});
      }
      rb5::motor::Event event;
      while (core->pop_event(event)) emit(to_json(event));
      // The watchdog test's witness: when the PWM outputs actually reach zero.
      const auto& duty = core->outputs().duty;
      const bool now_moving = duty.left != 0.0f || duty.right != 0.0f;
      if (moving && !now_moving) {
        emit({{"event", "motors_stopped"},
              {"t_ms", in.now_ms},
              {"mode", rb5::motor::to_string(core->mode())},
              {"ms_since_last_valid", in.now_ms - core->last_valid_ms()}});
      } else if (!moving && now_moving) {
        emit({{"event", "motors_moving"}, {"t_ms", in.now_ms}});
      }
      moving = now_moving;
    }
    emit({{"event", "exit"},
          {"t_ms", now_ms()},
          {"rx_ok", core->rx_counters().ok},
          {"rx_errors", core->rx_counters().errors()},
          {"watchdog_trips", core->watchdog_trips()}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rb5-motor-emulator: %s\n", e.what());
    return 1;
  }
  return 0;
}
