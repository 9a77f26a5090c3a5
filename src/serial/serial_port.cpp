// termios + poll(2): no thread, no signal handler; every call returns within its timeout.
#include "serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace rb5 {

namespace {

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

unsigned baud_to_speed(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return 0;
  }
}

SerialPort::~SerialPort() {
  close();
}

void SerialPort::open(const SerialOptions& options) {
  close();
  options_ = options;
  const unsigned speed = baud_to_speed(options.baud);
  if (speed == 0) {
    throw SerialError("serial " + options.device + ": unsupported baud rate " +
                      std::to_string(options.baud));
  }
  // Non-blocking so that neither open (modem lines) nor read can stall the caller; poll waits.
  const int fd = ::open(options.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw SerialError("serial " + options.device + ": cannot open: " + errno_text());
  fd_ = fd;
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail("not a terminal");
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) fail("cannot set baud");
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail("cannot configure");
  // Stale bytes from before this open (a previous session) would be parsed as fresh data.
  ::tcflush(fd_, TCIOFLUSH);
}

void SerialPort::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SerialPort::fail(const std::string& what) {
  const std::string text = "serial " + options_.device + ": " + what + ": " + errno_text();
  close();
  throw SerialError(text);
}

void SerialPort::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) throw SerialError("serial " + options_.device + ": not open");
  const auto deadline = std::chrono::steady_clock::now() + options_.write_timeout;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) fail("write failed");
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      errno = ETIMEDOUT;
      fail("write timed out");
    }
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left.count()));
    if (r < 0 && errno != EINTR) fail("poll failed");
    if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
      errno = EIO;
      fail("device hung up");
    }
  }
}

std::size_t SerialPort::read_some(std::span<std::uint8_t> buffer,
                                  std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw SerialError("serial " + options_.device + ": not open");
  if (buffer.empty()) return 0;
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout.count() < 0 ? 0 : timeout.count()));
  if (r < 0) {
    if (errno == EINTR) return 0;
    fail("poll failed");
  }
  if (r == 0) return 0;
  if (p.revents & POLLNVAL) {
    errno = EBADF;
    fail("device gone");
  }
  // Data may still be queued together with a hang-up: deliver it first.
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR) && !(p.revents & (POLLHUP | POLLERR))) return 0;
  if (n == 0 && !(p.revents & (POLLHUP | POLLERR))) return 0;
  if (n == 0) errno = EIO;
  fail("device gone (hang-up or removed)");
}

}  // namespace rb5
