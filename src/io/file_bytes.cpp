#include "io/file_bytes.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rb5::io {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

// Reads all of `fd` (a regular file) into `out`, closing it.
template <typename Buffer>
void read_all(int fd, const std::filesystem::path& path, Buffer& out) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(path.string() + ": cannot stat (" + std::strerror(err) + ")");
  }
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (got < out.size()) {
    const ssize_t n = ::read(fd, reinterpret_cast<char*>(out.data()) + got, out.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(path.string() + ": read error (" + std::strerror(err) + ")");
    }
    if (n == 0) break;  // shrank while reading: what is there
    got += static_cast<std::size_t>(n);
  }
  out.resize(got);
  ::close(fd);
}

}  // namespace

void require_regular_file(int fd, const std::filesystem::path& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw std::runtime_error(path.string() + ": cannot stat (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error(path.string() + ": is " + kind_of(st.st_mode) +
                             ", not a regular file");
  }
}

int open_regular_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  }
  try {
    require_regular_file(fd, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  return fd;
}

std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path) {
  std::vector<std::uint8_t> bytes;
  read_all(open_regular_file(path), path, bytes);
  return bytes;
}

std::string read_file_text(const std::filesystem::path& path) {
  std::string text;
  read_all(open_regular_file(path), path, text);
  return text;
}

}  // namespace rb5::io
