#include "radio/emulated_radio_pair.hpp"

#include <atomic>
#include <stdexcept>
#include <thread>

namespace rb5::radio {
namespace {

using namespace std::chrono_literals;

const EmulatedRadioPairConfig& checked(const EmulatedRadioPairConfig& c) {
  if (c.max_queue < 1) throw std::invalid_argument("emulated radio pair: max_queue must be >= 1");
  if (c.hold_limit < 1ms || c.hold_limit > 10000ms)
    throw std::invalid_argument("emulated radio pair: hold_limit must be in [1, 10000] ms");
  return c;
}

/// Runs `move` (one move of the clock) over and over on a thread of its own while `work` runs.
template <class Move, class Work>
void with_clock_moving(Move&& move, Work&& work) {
  std::atomic<bool> moving{true};
  std::thread pacer([&] {
    while (moving) move();
  });
  try {
    work();
  } catch (...) {
    moving = false;
    pacer.join();
    throw;
  }
  moving = false;
  pacer.join();
}

}  // namespace

EmulatedRadioPair::EmulatedRadioPair(ManualClock& clock, EmulatedRadioPairConfig config)
    : clock_(clock), config_(checked(config)), host_(2, config_.channel, config_.module, clock_) {
  host_.start();
  for (int node = 0; node < 2; ++node) {
    ports_[static_cast<std::size_t>(node)].open({host_.slave_path(node), kRn2903Baud});
    drivers_[static_cast<std::size_t>(node)] = std::make_unique<Rn2903Driver>(
        ports_[static_cast<std::size_t>(node)], config_.driver, clock_);
  }
  // The modules reboot in simulated time: the clock moves while the drivers start them, 1 ms at
  // a time once the radio threads let it go (a command's reply takes none) and the modules have
  // acted at it (the banner after a reset is written, and held, at its time on any machine).
  with_clock_moving(
      [&] {
        clock_.wait_released(config_.hold_limit);
        clock_.advance(std::chrono::milliseconds(1));
        host_.catch_up(config_.hold_limit);
      },
      [&] {
        for (auto& d : drivers_) d->start();
      });
  for (int node = 0; node < 2; ++node) {
    workers_[static_cast<std::size_t>(node)] = std::make_unique<RadioWorker>(
        *drivers_[static_cast<std::size_t>(node)], config_.max_queue, clock_);
    workers_[static_cast<std::size_t>(node)]->start();
  }
}

EmulatedRadioPair::~EmulatedRadioPair() {
  stop();
}

bool EmulatedRadioPair::advance_to(Clock::time_point t) {
  bool ok = clock_.wait_released(config_.hold_limit);
  clock_.set(t);
  ok = host_.catch_up(config_.hold_limit) && ok;
  // The modules' lines at `t` (radio_rx, radio_tx_ok) hold the clock until a driver answers,
  // and the drivers and workers hold it on until the frame is queued.
  return clock_.wait_released(config_.hold_limit) && ok;
}

void EmulatedRadioPair::stop() {
  if (stopped_) return;
  stopped_ = true;
  // A worker may have a frame on air or wait for a reply in simulated time.
  with_clock_moving(
      [&] {
        clock_.advance(10ms);
        std::this_thread::sleep_for(1ms);
      },
      [&] {
        for (auto& w : workers_)
          if (w) w->stop();
      });
  host_.stop();
}

}  // namespace rb5::radio
