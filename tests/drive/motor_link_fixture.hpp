// Test fixture for MotorLink against the real rb5-motor-emulator binary over a pty.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "drive/motor_link.hpp"
#include "emulator_process.hpp"

namespace rb5::testing {

using namespace std::chrono_literals;

class MotorLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rb5_motor_link_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    link_ = (dir_ / "ttyTEENSY").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<EmulatorProcess> start_emulator(std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--link", link_};
    args.insert(args.end(), extra.begin(), extra.end());
    auto emu = std::make_unique<EmulatorProcess>(args);
    const auto ready = emu->wait_for_event("ready", 5s);
    EXPECT_TRUE(ready.has_value());
    if (ready) {
      EXPECT_EQ((*ready)["link"], link_);
    }
    return emu;
  }
  MotorLinkOptions options() const {
    MotorLinkOptions o;
    o.serial.device = link_;
    o.reconnect_period = 50ms;
    return o;
  }
  /// Runs the link for `duration`, calling `each` (the caller's control cycle) before each
  /// update.
  static void run(MotorLink& link, std::chrono::milliseconds duration,
                  const std::function<void()>& each = {}) {
    const auto end = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < end) {
      if (each) each();
      link.update(10ms);
    }
  }

  std::filesystem::path dir_;
  std::string link_;
};

/// Milliseconds of the first event after `from` (an index into events) matching `match`.
inline std::optional<int> first_after(const std::vector<nlohmann::json>& events, std::size_t from,
                                      const std::function<bool(const nlohmann::json&)>& match,
                                      std::size_t* index = nullptr) {
  for (std::size_t i = from; i < events.size(); ++i) {
    if (match(events[i])) {
      if (index) *index = i;
      return events[i]["t_ms"].get<int>();
    }
  }
  return std::nullopt;
}

}  // namespace rb5::testing
