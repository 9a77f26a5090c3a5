#include "radio/radio_worker.hpp"

#include <algorithm>
#include <exception>

namespace rb5::radio {
namespace {

// Wall clock: a queued frame waits at most this long for the receive window to end.
constexpr std::chrono::milliseconds kListen{20};

}  // namespace

RadioWorker::RadioWorker(FrameTransport& transport, std::size_t max_queue, const Clock& clock)
    : transport_(transport),
      max_queue_(std::max<std::size_t>(1, max_queue)),
      clock_(clock),
      simulated_(clock.wait_slice() != std::chrono::milliseconds::max()) {}

RadioWorker::~RadioWorker() {
  stop();
}

void RadioWorker::start() {
  if (running_.exchange(true)) return;
  // On a simulated clock the thread's hold is taken here, before it runs: its first poll (the
  // module starts listening) happens at this time, not at whatever time it is when the new thread
  // gets a core. The thread releases it.
  if (simulated_) clock_.hold();
  thread_ = std::thread([this] { run(); });
}

void RadioWorker::stop() {
  {
    std::lock_guard lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  for (; queue_holds_ > 0; --queue_holds_) clock_.release();
  outgoing_.clear();
}

bool RadioWorker::send(std::span<const std::uint8_t> frame) {
  {
    std::lock_guard lock(mutex_);
    if (!running_) return false;
    if (outgoing_.size() >= max_queue_) {
      outgoing_.pop_front();
      ++stats_.dropped_outgoing;
    }
    outgoing_.emplace_back(frame.begin(), frame.end());
    // The idle worker lets the clock run: the frame holds it until the worker has woken (and
    // holds it itself). A busy worker holds it already, or has a frame on air (which must end).
    if (idle_ && simulated_) {
      clock_.hold();
      ++queue_holds_;
    }
  }
  wake_.notify_one();
  return true;
}

std::optional<ReceivedFrame> RadioWorker::receive(std::chrono::milliseconds) {
  std::lock_guard lock(mutex_);
  if (incoming_.empty()) return std::nullopt;
  ReceivedFrame frame = std::move(incoming_.front());
  incoming_.pop_front();
  return frame;
}

RadioWorkerStats RadioWorker::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void RadioWorker::run() {
  if (simulated_) {
    run_held();
  } else {
    run_on_wall();
  }
}

void RadioWorker::transmit(const std::vector<std::uint8_t>& frame, bool held) {
  bool sent = false;
  try {
    sent = held ? transport_.send_held(frame, clock_) : transport_.send(frame);
  } catch (const std::exception&) {
    sent = false;  // the port went away: counted; the driver recovers on a later call
  }
  std::lock_guard lock(mutex_);
  ++(sent ? stats_.sent : stats_.send_failures);
}

std::optional<std::vector<std::uint8_t>> RadioWorker::take_outgoing() {
  std::lock_guard lock(mutex_);
  if (outgoing_.empty()) return std::nullopt;
  std::vector<std::uint8_t> frame = std::move(outgoing_.front());
  outgoing_.pop_front();
  return frame;
}

void RadioWorker::keep(ReceivedFrame frame) {
  std::lock_guard lock(mutex_);
  if (incoming_.size() >= max_queue_) {
    incoming_.pop_front();
    ++stats_.dropped_incoming;
  }
  incoming_.push_back(std::move(frame));
  ++stats_.received;
}

void RadioWorker::run_on_wall() {
  while (running_) {
    if (auto out = take_outgoing()) {
      transmit(*out, false);
      continue;
    }
    std::optional<ReceivedFrame> frame;
    try {
      frame = transport_.receive(kListen);
    } catch (const std::exception&) {
      std::this_thread::sleep_for(kListen);
    }
    if (frame) keep(std::move(*frame));
  }
}

void RadioWorker::run_held() {
  // The thread's own hold (taken by start()): kept while it works, lifted while it waits (and
  // by the driver while a frame is on air).
  struct Adopted {
    const Clock& clock;
    ~Adopted() { clock.release(); }
  } working{clock_};
  while (running_) {
    if (auto out = take_outgoing()) {
      transmit(*out, true);
      continue;
    }
    // A poll: whatever the module sent is read now, without waiting in simulated time (which a
    // held clock would never let pass). A frame found is queued before the hold is lifted.
    std::optional<ReceivedFrame> frame;
    try {
      frame = transport_.receive(std::chrono::milliseconds(0));
    } catch (const std::exception&) {
      frame.reset();  // the port went away: the driver recovers on a later call
    }
    if (frame) {
      keep(std::move(*frame));
      continue;
    }
    std::unique_lock lock(mutex_);
    if (!outgoing_.empty() || !running_) continue;
    idle_ = true;
    clock_.release();
    // Listening: the clock may run. The module's own lines hold it (the emulator host), a
    // queued frame holds it (send()); the wall-time slice bounds how late either is seen.
    wake_.wait_for(lock, clock_.wait_slice(), [&] { return !outgoing_.empty() || !running_; });
    clock_.hold();
    idle_ = false;
    for (; queue_holds_ > 0; --queue_holds_) clock_.release();
  }
}

}  // namespace rb5::radio
