#include "radio/estop_latch_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rb5::radio {
namespace {

constexpr const char* kLatched = "rb5-estop-latch 1\nlatched 1\n";
constexpr const char* kReleased = "rb5-estop-latch 1\nlatched 0\n";
constexpr std::size_t kMaxBytes = 64;  // the file is 28 bytes; anything larger is not ours

}  // namespace

TeleopBootState EstopLatchFile::load() const {
  // O_NONBLOCK: a FIFO in its place must not hang the robot's start-up.
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ENOENT) return {};
    throw std::runtime_error("cannot read e-stop latch file " + path_ + ": " +
                             std::strerror(errno));
  }
  struct stat st {};
  std::string text;
  bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (regular) {
    char buffer[kMaxBytes + 1];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) text.assign(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  if (!regular) throw std::runtime_error("e-stop latch file " + path_ + " is not a regular file");
  if (text == kLatched) return {true};
  if (text == kReleased) return {false};
  throw std::runtime_error("e-stop latch file " + path_ +
                           " is not valid (expected 'rb5-estop-latch 1' and 'latched 0|1'); "
                           "refusing to guess whether the e-stop was released");
}

void EstopLatchFile::save(bool latched) {
  const std::string data = latched ? kLatched : kReleased;
  const std::string tmp = path_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0)
    throw std::runtime_error("cannot write e-stop latch file " + tmp + ": " + std::strerror(errno));
  const bool ok = ::write(fd, data.data(), data.size()) == static_cast<ssize_t>(data.size()) &&
                  ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot save e-stop latch to " + path_ + ": " +
                             std::strerror(ok ? errno : err));
}

}  // namespace rb5::radio
