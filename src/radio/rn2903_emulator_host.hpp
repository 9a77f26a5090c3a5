// Runs emulated RN2903s behind pseudo-terminals, joined by a SimulatedChannel, on a background
// thread in real (steady-clock) time, or on a simulation's clock: client code opens slave_path(i)
// as a serial port and talks to it as to the module. Used by the tests and by the
// rb5-radio-emulator program.
#pragma once

#include <atomic>
#include <condition_variable>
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

  /// For the owner of a simulated clock, after it moved the clock: waits (wall time, at most
  /// `wall_limit`) until the host has run once at the clock's present time, so that every frame
  /// ending by then has been delivered and every transmission ending by then reported, as the
  /// modules would have done, whatever wall time this thread was given. False on the limit.
  bool catch_up(std::chrono::milliseconds wall_limit);

  /// Runs `fn` on the emulator or the channel under the host's lock (fault injection, stats).
  void with_module(int node, const std::function<void(Rn2903Emulator&)>& fn);
  void with_channel(const std::function<void(SimulatedChannel&)>& fn);

 private:
  struct Node {
    std::unique_ptr<PseudoTerminal> pty;
    Rn2903Emulator module;
    bool holding_clock = false;  ///< a line of the module's own is not answered yet
  };
  void run();
  void write_lines(Node& node, const std::vector<std::string>& lines);
  /// The module's own lines (radio_rx, radio_tx_ok, radio_err, the banner): the driver answers
  /// each with a command within a few ms on the real part, so the clock is held (Clock::hold)
  /// from the line until the node's next bytes: this thread's and the driver's wall-time wake-up
  /// is no simulated time.
  void write_own_lines(Node& node, const std::vector<std::string>& lines);
  double now_ms() const;

  std::vector<std::unique_ptr<Node>> nodes_;
  SimulatedChannel channel_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  const Clock& clock_;
  Clock::time_point epoch_;
  int wake_fd_ = -1;  ///< eventfd: catch_up() wakes the host's poll
  std::mutex pass_mutex_;
  std::condition_variable pass_done_;
  Clock::time_point passed_until_{};  ///< the clock's time at the start of the last full pass
};

}  // namespace rb5::radio
