#include "radio/link_counters.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rb5::radio {

void save_link_counters(const std::string& path, const LinkCounters& counters,
                        std::uint32_t tx_reserve) {
  const std::uint64_t reserved = std::uint64_t{counters.tx_next} + tx_reserve;
  const std::uint32_t tx =
      reserved > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(reserved);
  std::ostringstream text;
  text << "rb5-link-counters 1\n"
       << "tx_next " << tx << "\n"
       << "rx_any " << (counters.rx.any_accepted ? 1 : 0) << "\n"
       << "rx_highest " << counters.rx.highest << "\n";
  const std::string data = text.str();
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  const bool ok = ::write(fd, data.data(), data.size()) == static_cast<ssize_t>(data.size()) &&
                  ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot save link counters to " + path + ": " + std::strerror(errno));
}

std::optional<LinkCounters> load_link_counters(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    if (errno == ENOENT) return std::nullopt;
    throw std::runtime_error("cannot read link counters " + path + ": " + std::strerror(errno));
  }
  std::string magic, key;
  int version = 0, any = 0;
  std::uint64_t tx = 0, highest = 0;
  in >> magic >> version >> key >> tx;
  const bool head_ok = magic == "rb5-link-counters" && version == 1 && key == "tx_next";
  in >> key >> any;
  const bool any_ok = key == "rx_any" && (any == 0 || any == 1);
  in >> key >> highest;
  if (!in || !head_ok || !any_ok || key != "rx_highest" || tx > 0xFFFFFFFFu ||
      highest > 0xFFFFFFFFu)
    throw std::runtime_error("link counters file " + path +
                             " is not valid (expected rb5-link-counters 1, tx_next, rx_any, "
                             "rx_highest); refusing to guess counters");
  LinkCounters c;
  c.tx_next = static_cast<std::uint32_t>(tx);
  c.rx.any_accepted = any == 1;
  c.rx.highest = static_cast<std::uint32_t>(highest);
  c.rx.seen_mask = c.rx.any_accepted ? ~std::uint64_t{0} : 0;
  return c;
}

}  // namespace rb5::radio
