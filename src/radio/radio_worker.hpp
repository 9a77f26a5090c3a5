// A radio transport on its own thread: the RN2903 driver blocks for a command's reply and for a
// whole transmission (its time on air), which must not pause the control loop. The worker thread
// owns the driver; the loop sees a FrameTransport that never blocks: send() queues a frame,
// receive() takes one that arrived. Used by `rb5 robot --sim` for the robot's radio and the
// simulated base station's, and by the radio link tests.
//
// On a simulated clock (one with holds, ManualClock) the worker holds the clock whenever it has
// something to do, so that the wall time its thread takes is no simulated time: a queued frame
// holds it until the driver has it on air, a frame the driver took from the module holds it
// until it is in the queue (the driver's own holds cover the serial exchanges in between). It
// lets the clock run only while it listens with nothing queued, or while a frame is on air.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "radio/frame_transport.hpp"

namespace rb5::radio {

struct RadioWorkerStats {
  std::size_t sent = 0;
  std::size_t send_failures = 0;
  std::size_t received = 0;
  std::size_t dropped_outgoing = 0;  ///< queue full: the oldest frame was dropped
  std::size_t dropped_incoming = 0;
};

class RadioWorker : public FrameTransport {
 public:
  /// `transport` (the driver) is used only by the worker thread from start() to stop(), and must
  /// outlive the worker. `max_queue` frames each way at most (older ones are dropped). `clock`
  /// is the driver's (it must outlive the worker).
  explicit RadioWorker(FrameTransport& transport, std::size_t max_queue = 16,
                       const Clock& clock = wall_clock());
  ~RadioWorker() override;
  RadioWorker(const RadioWorker&) = delete;
  RadioWorker& operator=(const RadioWorker&) = delete;

  void start();
  /// Ends the thread; on a simulated clock its owner must keep the clock moving meanwhile (a
  /// frame on air ends in simulated time).
  void stop();

  /// Queued for the worker; false only when stopped. Whether the radio sent it shows in stats().
  bool send(std::span<const std::uint8_t> frame) override;
  /// A frame that arrived, or nothing; `timeout` is ignored (never blocks).
  std::optional<ReceivedFrame> receive(std::chrono::milliseconds timeout) override;
  RadioWorkerStats stats() const;

 private:
  void run();
  /// The wall clock: blocking receive windows, no holds.
  void run_on_wall();
  /// A clock with holds: the driver is polled, the thread holds the clock while it works.
  void run_held();
  void transmit(const std::vector<std::uint8_t>& frame, bool held);
  std::optional<std::vector<std::uint8_t>> take_outgoing();
  void keep(ReceivedFrame frame);

  FrameTransport& transport_;
  std::size_t max_queue_;
  const Clock& clock_;
  const bool simulated_;  ///< clock_ has holds (its wait_slice is finite)
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::vector<std::uint8_t>> outgoing_;
  std::deque<ReceivedFrame> incoming_;
  bool idle_ = false;    ///< the held worker waits with the clock released (under mutex_)
  int queue_holds_ = 0;  ///< holds send() took for the idle worker (under mutex_)
  RadioWorkerStats stats_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace rb5::radio
