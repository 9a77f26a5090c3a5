// An openpty(3) pair in raw mode: the master side stands for the device (an emulated board or
// radio), the slave path is what the code under test opens as its serial port. For tests and
// emulators. Optionally publishes a stable symlink to the slave (like socat's link=).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace rb5 {

class PseudoTerminal {
 public:
  /// Opens the pair (raw 8N1, no echo). Throws SerialError on failure.
  /// The object keeps a descriptor on the slave itself, so the master never sees a hang-up
  /// while the client closes and reopens the slave (a board does not care either).
  PseudoTerminal();
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  int master_fd() const { return master_fd_; }
  /// e.g. /dev/pts/7
  const std::string& slave_path() const { return slave_path_; }

  /// Creates a symlink `link_path` -> slave_path(); removed again by the destructor if it still
  /// points to this pair. Replaces (atomically) only an old link into /dev/pts/ (left by an
  /// emulator that was killed); anything else at `link_path` (a file, a folder, another link)
  /// is never removed: throws SerialError, as on any other failure.
  void create_link(const std::string& link_path);
  const std::string& link_path() const { return link_path_; }
  /// Removes the symlink now (the device "disappears" for clients that open by that name).
  void remove_link();

  /// Writes as much as the slave's queue takes without blocking; returns the bytes written.
  /// A board with no host reading drops its output the same way.
  std::size_t write_master(std::span<const std::uint8_t> bytes);
  /// Reads what the client wrote within `timeout`; returns 0 on timeout.
  std::size_t read_master(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout);

 private:
  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace rb5
