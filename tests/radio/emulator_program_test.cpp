// The rb5-radio-emulator program: started as a process, its two devices (published as stable
// symlinks) are driven by two Rn2903Drivers; SIGTERM stops it with statistics and exit code 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "radio/rn2903_driver.hpp"
#include "test_support.hpp"

extern char** environ;

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

TEST(EmulatorProgram, TwoDevicesExchangeFramesAndStatsArePrinted) {
  testing::ScratchDir dir;
  const std::string robot_link = dir.file("robot"), base_link = dir.file("base");
  const std::string out_path = dir.file("stdout.txt");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::vector<std::string> args = {RB5_RADIO_EMULATOR, "--link-robot", robot_link, "--link-base",
                                   base_link,          "--seed",       "3"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, RB5_RADIO_EMULATOR, &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);

  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (!(std::filesystem::exists(robot_link) && std::filesystem::exists(base_link)) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(std::filesystem::exists(base_link));
  {
    SerialPort robot_port, base_port;
    robot_port.open({robot_link, 57600});
    base_port.open({base_link, 57600});
    Rn2903DriverConfig config;
    config.lora.spreading_factor = 7;
    config.lora.bandwidth_khz = 500;
    Rn2903Driver robot(robot_port, config), base(base_port, config);
    robot.start();
    base.start();
    EXPECT_FALSE(robot.receive(20ms));  // listening
    const std::vector<std::uint8_t> frame{0x41, 0x01, 0x00, 0x00, 0x00, 0x32, 1, 2, 3, 4};
    ASSERT_EQ(base.transmit(frame), TxStatus::sent);
    const auto got = robot.receive(1s);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->bytes, frame);
  }
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::stringstream out;
  out << std::ifstream(out_path).rdbuf();
  EXPECT_NE(out.str().find("channel: sent 1 lost 0"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("robot: sent 0 received 1"), std::string::npos) << out.str();
}

// The program as a process with `args`; stdout goes to `out_path`.
pid_t spawn_emulator(std::vector<std::string> args, const std::string& out_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::string program = RB5_RADIO_EMULATOR;
  std::vector<char*> argv{program.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, RB5_RADIO_EMULATOR, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

TEST(EmulatorProgram, EmulatesFirmware103WithoutRxstop) {
  testing::ScratchDir dir;
  const std::string robot_link = dir.file("robot"), base_link = dir.file("base");
  const pid_t pid = spawn_emulator({"--link-robot", robot_link, "--link-base", base_link,
                                    "--firmware", "1.0.3", "--reset-ms", "100"},
                                   dir.file("stdout.txt"));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + 3s;
  while (!(std::filesystem::exists(robot_link) && std::filesystem::exists(base_link)) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(std::filesystem::exists(base_link));
  {
    SerialPort robot_port, base_port;
    robot_port.open({robot_link, 57600});
    base_port.open({base_link, 57600});
    Rn2903DriverConfig config;
    config.lora.spreading_factor = 7;
    config.lora.bandwidth_khz = 500;
    Rn2903Driver robot(robot_port, config), base(base_port, config);
    robot.start();
    base.start();
    EXPECT_EQ(robot.firmware().number_text(), "1.0.3");
    EXPECT_FALSE(robot.has_rxstop());
    EXPECT_FALSE(robot.receive(20ms));  // listening until the watchdog
    const std::vector<std::uint8_t> frame{1, 2, 3, 4};
    ASSERT_EQ(base.transmit(frame), TxStatus::sent);
    const auto got = robot.receive(1s);
    ASSERT_TRUE(got);
    EXPECT_EQ(got->bytes, frame);
    EXPECT_FALSE(got->rssi_dbm);  // no `radio get rssi` on 1.0.3
  }
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
}  // namespace rb5::radio
