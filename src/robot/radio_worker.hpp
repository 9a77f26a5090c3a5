// A radio transport on its own thread: the RN2903 driver blocks for a command's reply and for a
// whole transmission (its time on air), which must not pause the control loop. The worker thread
// owns the driver; the loop sees a FrameTransport that never blocks: send() queues a frame,
// receive() takes one that arrived. Used by `rb5 robot` for the robot's radio and by the
// simulated base station for its own.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "common/clock.hpp"
#include "radio/frame_transport.hpp"

namespace rb5::robot {

struct RadioWorkerStats {
  std::size_t sent = 0;
  std::size_t send_failures = 0;
  std::size_t received = 0;
  std::size_t dropped_outgoing = 0;  ///< queue full: the oldest frame was dropped
  std::size_t dropped_incoming = 0;
};

class RadioWorker : public radio::FrameTransport {
 public:
  /// `transport` (the driver) is used only by the worker thread from start() to stop(), and must
  /// outlive the worker. `max_queue` frames each way at most (older ones are dropped). Each
  /// queued frame holds `clock` (the driver's; it must outlive the worker) until the worker hands
  /// it to the driver: on a simulated clock, the wall time this thread takes to pick a frame up
  /// is no simulated time (it is microseconds on the robot).
  explicit RadioWorker(radio::FrameTransport& transport, std::size_t max_queue = 16,
                       const Clock& clock = wall_clock());
  ~RadioWorker() override;
  RadioWorker(const RadioWorker&) = delete;
  RadioWorker& operator=(const RadioWorker&) = delete;

  void start();
  void stop();

  /// Queued for the worker; false only when stopped. Whether the radio sent it shows in stats().
  bool send(std::span<const std::uint8_t> frame) override;
  /// A frame that arrived, or nothing; `timeout` is ignored (never blocks).
  std::optional<radio::ReceivedFrame> receive(std::chrono::milliseconds timeout) override;
  RadioWorkerStats stats() const;

 private:
  void run();

  radio::FrameTransport& transport_;
  std::size_t max_queue_;
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::deque<std::vector<std::uint8_t>> outgoing_;
  std::deque<radio::ReceivedFrame> incoming_;
  RadioWorkerStats stats_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace rb5::robot
