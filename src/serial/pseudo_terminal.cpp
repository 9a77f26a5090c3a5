#include "serial/pseudo_terminal.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "serial/serial_port.hpp"

namespace rb5 {

PseudoTerminal::PseudoTerminal() {
  std::array<char, 128> name{};
  termios tio{};
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  ::cfsetispeed(&tio, B115200);
  ::cfsetospeed(&tio, B115200);
  if (::openpty(&master_fd_, &slave_fd_, name.data(), &tio, nullptr) != 0) {
    throw SerialError(std::string("pseudo-terminal: openpty failed: ") + std::strerror(errno));
  }
  slave_path_ = name.data();
  ::fcntl(master_fd_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_fd_, F_SETFD, FD_CLOEXEC);
  ::fcntl(master_fd_, F_SETFL, ::fcntl(master_fd_, F_GETFL) | O_NONBLOCK);
}

PseudoTerminal::~PseudoTerminal() {
  remove_link();
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
}

namespace {

// A symlink into /dev/pts/: the link an earlier emulator left behind (killed before its
// destructor ran). The only thing create_link() replaces.
bool is_pty_link(const std::string& path) {
  std::array<char, 256> target{};
  const ssize_t n = ::readlink(path.c_str(), target.data(), target.size() - 1);
  return n > 0 &&
         std::string(target.data(), static_cast<std::size_t>(n)).rfind("/dev/pts/", 0) == 0;
}

}  // namespace

void PseudoTerminal::create_link(const std::string& link_path) {
  const auto fail = [&](const std::string& why) {
    throw SerialError("pseudo-terminal: cannot create link " + link_path + ": " + why);
  };
  // A new name: symlink() never replaces anything (EEXIST if something appeared meanwhile).
  if (::symlink(slave_path_.c_str(), link_path.c_str()) == 0) {
    link_path_ = link_path;
    return;
  }
  if (errno != EEXIST) fail(std::strerror(errno));
  // Something is there: never remove what an emulator did not create (a user's file, folder or
  // other link). An old pty link is replaced atomically (symlink to a temporary name, renamed
  // over it), so clients never see a gap.
  if (!is_pty_link(link_path)) {
    fail("it exists and is not a pseudo-terminal link (refusing to replace it)");
  }
  const std::string tmp = link_path + ".tmp" + std::to_string(::getpid());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0) fail(std::strerror(errno));
  if (::rename(tmp.c_str(), link_path.c_str()) != 0) {
    const std::string text = std::strerror(errno);
    ::unlink(tmp.c_str());  // the link just made, nothing else
    fail(text);
  }
  link_path_ = link_path;
}

void PseudoTerminal::remove_link() {
  if (link_path_.empty()) return;
  std::array<char, 256> target{};
  const ssize_t n = ::readlink(link_path_.c_str(), target.data(), target.size() - 1);
  // Another emulator may have taken the name over since: leave its link alone.
  if (n > 0 && slave_path_ == std::string(target.data(), static_cast<std::size_t>(n))) {
    ::unlink(link_path_.c_str());
  }
  link_path_.clear();
}

std::size_t PseudoTerminal::write_master(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(master_fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // queue full (EAGAIN): drop the rest
    }
  }
  return done;
}

std::size_t PseudoTerminal::read_master(std::span<std::uint8_t> buffer,
                                        std::chrono::milliseconds timeout) {
  if (buffer.empty()) return 0;
  pollfd p{master_fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, static_cast<int>(timeout.count() < 0 ? 0 : timeout.count()));
  if (r <= 0) return 0;
  const ssize_t n = ::read(master_fd_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace rb5
