// Runs emulated RN2903s behind pseudo-terminals, joined by a SimulatedChannel, on a background
// thread in real (steady-clock) time, or on a simulation's clock: client code opens slave_path(i)
// as a serial port and talks to it as to the module. Used by the tests and by the
// rb5-radio-emulator program.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "radio/rn2903_emulator.hpp"
#include "radio/rn2903_reply.hpp"
#include "radio/simulated_channel.hpp"
#include "serial/pseudo_terminal.hpp"

namespace rb5::radio {

class Rn2903EmulatorHost {
 public:
  /// `node_count` modules (2: robot and base station), sharing one channel. The modules' time
  /// (airtime, receive windows, reboot) is `clock`'s, which must outlive the host.
  Rn2903EmulatorHost(int node_count, ChannelConfig channel, Rn2903EmulatorConfig module = {},
                     const Clock& clock = wall_clock());
  ~Rn2903EmulatorHost();
  Rn2903EmulatorHost(const Rn2903EmulatorHost&) = delete;
  Rn2903EmulatorHost& operator=(const Rn2903EmulatorHost&) = delete;

  void start();
  void stop();

  const std::string& slave_path(int node) const;
  /// Publishes a stable symlink to node's pseudo-terminal (like socat's link=).
  void create_link(int node, const std::string& link_path);

  /// Runs `fn` on the emulator or the channel under the host's lock (fault injection, stats).
  void with_module(int node, const std::function<void(Rn2903Emulator&)>& fn);
  void with_channel(const std::function<void(SimulatedChannel&)>& fn);

 private:
  struct Node {
    std::unique_ptr<PseudoTerminal> pty;
    Rn2903Emulator module;
  };
  void run();
  void write_lines(Node& node, const std::vector<std::string>& lines);
  double now_ms() const;

  std::vector<std::unique_ptr<Node>> nodes_;
  SimulatedChannel channel_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  const Clock& clock_;
  Clock::time_point epoch_;
};

}  // namespace rb5::radio
