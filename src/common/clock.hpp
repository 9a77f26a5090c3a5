// Where a link reads the time: the wall (steady) clock on the robot, a simulation's clock in a
// simulation, so that the motor link, the RN2903 driver and the emulators can run faster than
// real time in step with the simulated world. Blocking waits on devices stay in wall time (a
// clock only says what time it is); a caller on a simulated clock polls with zero waits.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

namespace rb5 {

class Clock {
 public:
  using time_point = std::chrono::steady_clock::time_point;
  using duration = std::chrono::steady_clock::duration;
  virtual ~Clock() = default;
  virtual time_point now() const = 0;
  /// The longest one blocking device wait may last (in wall time) before the clock is read
  /// again: a clock that may run faster than the wall needs short slices.
  virtual std::chrono::milliseconds wait_slice() const { return std::chrono::milliseconds::max(); }
  /// A thread holds the clock while it waits for something that takes (almost) no time on the
  /// real part, e.g. a serial command's reply: a simulation does not advance a held clock (for a
  /// while, see ManualClock::wait_released), so that the thread's wall-time delay is not taken
  /// for simulated time. No-op on the wall clock. Use ClockHold.
  virtual void hold() const {}
  virtual void release() const {}
};

/// Holds `clock` for its lifetime (see Clock::hold).
class ClockHold {
 public:
  explicit ClockHold(const Clock& clock) : clock_(clock) { clock_.hold(); }
  ~ClockHold() { clock_.release(); }
  ClockHold(const ClockHold&) = delete;
  ClockHold& operator=(const ClockHold&) = delete;

 private:
  const Clock& clock_;
};

/// std::chrono::steady_clock.
class WallClock final : public Clock {
 public:
  time_point now() const override { return std::chrono::steady_clock::now(); }
};

/// The process's wall clock: the default of every link, so existing callers are unchanged.
inline const Clock& wall_clock() {
  static const WallClock clock;
  return clock;
}

/// A clock its owner sets (a simulation runner), readable from any thread. It starts at
/// `start` (default 1000 s, so that time points left at their epoch by a link, meaning "never",
/// read as long ago, as they do on the steady clock), and never goes back.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(time_point start = time_point(std::chrono::seconds(1000)))
      : ticks_(start.time_since_epoch().count()) {}
  time_point now() const override {
    return time_point(duration(ticks_.load(std::memory_order_acquire)));
  }
  /// Moves the clock to `t`; an earlier `t` is ignored (time does not go back).
  void set(time_point t) {
    const duration::rep wanted = t.time_since_epoch().count();
    duration::rep current = ticks_.load(std::memory_order_relaxed);
    while (wanted > current &&
           !ticks_.compare_exchange_weak(current, wanted, std::memory_order_release)) {
    }
  }
  void advance(duration d) { set(now() + d); }
  std::chrono::milliseconds wait_slice() const override { return std::chrono::milliseconds(1); }
  void hold() const override { holds_.fetch_add(1, std::memory_order_acq_rel); }
  void release() const override { holds_.fetch_sub(1, std::memory_order_acq_rel); }
  int holds() const { return holds_.load(std::memory_order_acquire); }
  /// Waits in wall time until no thread holds the clock, at most `wall_limit` (a guard: a holder
  /// whose device never answers must still see its own timeout come). False if still held.
  bool wait_released(std::chrono::microseconds wall_limit) const {
    if (holds() == 0) return true;
    const auto end = std::chrono::steady_clock::now() + wall_limit;
    while (holds() != 0) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    return true;
  }

 private:
  std::atomic<duration::rep> ticks_;
  mutable std::atomic<int> holds_{0};
};

}  // namespace rb5
