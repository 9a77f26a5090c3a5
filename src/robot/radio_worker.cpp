#include "robot/radio_worker.hpp"

#include <exception>

namespace rb5::robot {

RadioWorker::RadioWorker(radio::FrameTransport& transport, std::size_t max_queue,
                         const Clock& clock)
    : transport_(transport), max_queue_(std::max<std::size_t>(1, max_queue)), clock_(clock) {}

RadioWorker::~RadioWorker() {
  stop();
}

void RadioWorker::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void RadioWorker::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  for (std::size_t i = 0; i < outgoing_.size(); ++i) clock_.release();
  outgoing_.clear();
}

bool RadioWorker::send(std::span<const std::uint8_t> frame) {
  std::lock_guard lock(mutex_);
  if (!running_) return false;  // checked under the lock: stop() releases what is queued
  if (outgoing_.size() >= max_queue_) {
    outgoing_.pop_front();
    ++stats_.dropped_outgoing;
  } else {
    clock_.hold();  // one hold per queued frame, released when the driver takes it
  }
  outgoing_.emplace_back(frame.begin(), frame.end());
  return true;
}

std::optional<radio::ReceivedFrame> RadioWorker::receive(std::chrono::milliseconds) {
  std::lock_guard lock(mutex_);
  if (incoming_.empty()) return std::nullopt;
  radio::ReceivedFrame frame = std::move(incoming_.front());
  incoming_.pop_front();
  return frame;
}

RadioWorkerStats RadioWorker::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RadioWorker::run() {
  // Short receive windows: a queued frame waits at most this long (on the driver's clock).
  constexpr std::chrono::milliseconds kListen{20};
  while (running_) {
    std::optional<std::vector<std::uint8_t>> out;
    {
      std::lock_guard lock(mutex_);
      if (!outgoing_.empty()) {
        out = std::move(outgoing_.front());
        outgoing_.pop_front();
      }
    }
    if (out) {
      // The driver holds the clock itself for the commands that put the frame on air.
      clock_.release();
      bool sent = false;
      try {
        sent = transport_.send(*out);
      } catch (const std::exception&) {
        sent = false;  // the port went away: counted; the driver recovers on a later call
      }
      std::lock_guard lock(mutex_);
      ++(sent ? stats_.sent : stats_.send_failures);
      continue;
    }
    std::optional<radio::ReceivedFrame> frame;
    try {
      frame = transport_.receive(kListen);
    } catch (const std::exception&) {
      std::this_thread::sleep_for(kListen);
    }
    if (!frame) continue;
    std::lock_guard lock(mutex_);
    if (incoming_.size() >= max_queue_) {
      incoming_.pop_front();
      ++stats_.dropped_incoming;
    }
    incoming_.push_back(std::move(*frame));
    ++stats_.received;
  }
}

}  // namespace rb5::robot
