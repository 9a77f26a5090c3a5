// The serial transport over a real pseudo-terminal pair.
#include "serial/serial_port.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "serial/pseudo_terminal.hpp"

namespace rb5 {
namespace {

using namespace std::chrono_literals;

std::vector<std::uint8_t> read_exactly(SerialPort& port, std::size_t n) {
  std::vector<std::uint8_t> out;
  std::array<std::uint8_t, 64> buf{};
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) {
    const std::size_t got = port.read_some(buf, 50ms);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(got));
  }
  return out;
}

TEST(SerialPort, BytesFlowBothWaysRawAndBinary) {
  PseudoTerminal pty;
  SerialPort port;
  port.open({.device = pty.slave_path(), .baud = 57600});
  ASSERT_TRUE(port.is_open());
  // Every byte value, including the ones a cooked tty would eat (\r, ^C, ^D, XON/XOFF).
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(pty.write_master(all), all.size());
  EXPECT_EQ(read_exactly(port, all.size()), all);

  port.write(all);
  std::vector<std::uint8_t> back;
  std::array<std::uint8_t, 512> buf{};
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (back.size() < all.size() && std::chrono::steady_clock::now() < deadline) {
    const std::size_t n = pty.read_master(buf, 50ms);
    back.insert(back.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  EXPECT_EQ(back, all);
}

TEST(SerialPort, ConfiguresRequestedBaud) {
  PseudoTerminal pty;
  SerialPort port;
  port.open({.device = pty.slave_path(), .baud = 57600});
  termios tio{};
  // The slave's settings are shared by every descriptor on it.
  const int fd = ::open(pty.slave_path().c_str(), O_RDWR | O_NOCTTY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::tcgetattr(fd, &tio), 0);
  ::close(fd);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B57600));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_lflag & ICANON, 0u);
  EXPECT_EQ(tio.c_lflag & ECHO, 0u);
}

TEST(SerialPort, ReadTimesOutWithZero) {
  PseudoTerminal pty;
  SerialPort port;
  port.open({.device = pty.slave_path()});
  std::array<std::uint8_t, 8> buf{};
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(port.read_some(buf, 30ms), 0u);
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(elapsed, 25ms);
  EXPECT_LT(elapsed, 1s);
}

TEST(SerialPort, MissingDeviceAndBadBaudThrowNamingTheDevice) {
  SerialPort port;
  try {
    port.open({.device = "/nonexistent/ttyRB5"});
    FAIL() << "open succeeded";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyRB5"), std::string::npos);
  }
  EXPECT_FALSE(port.is_open());
  PseudoTerminal pty;
  EXPECT_THROW(port.open({.device = pty.slave_path(), .baud = 12345}), SerialError);
  EXPECT_THROW(port.open({.device = "/dev/null"}), SerialError);  // not a terminal
  EXPECT_FALSE(port.is_open());
}

TEST(SerialPort, HangUpIsASerialErrorAndClosesThePort) {
  auto pty = std::make_unique<PseudoTerminal>();
  SerialPort port;
  port.open({.device = pty->slave_path()});
  const std::array<std::uint8_t, 3> last{1, 2, 3};
  pty->write_master(last);
  pty.reset();  // the device goes away with bytes still queued
  std::array<std::uint8_t, 8> buf{};
  std::vector<std::uint8_t> got;
  bool threw = false;
  for (int i = 0; i < 10 && !threw; ++i) {
    try {
      const std::size_t n = port.read_some(buf, 100ms);
      got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    } catch (const SerialError&) {
      threw = true;
    }
  }
  EXPECT_TRUE(threw);
  EXPECT_FALSE(port.is_open());
  EXPECT_THROW(port.write(last), SerialError);
}

TEST(PseudoTerminal, LinkFollowsTheSlaveAndIsRemoved) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rb5_pty_link_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string link = (dir / "ttyRB5").string();
  {
    PseudoTerminal pty;
    pty.create_link(link);
    EXPECT_EQ(std::filesystem::read_symlink(link).string(), pty.slave_path());
    SerialPort port;
    port.open({.device = link});
    EXPECT_TRUE(port.is_open());
  }
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(link)));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rb5
