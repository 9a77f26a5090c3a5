// Runs a RobotLink over a FrameTransport on its own thread, as the robot's main loop would, and
// records what it accepted and did, for the end-to-end tests.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "radio/base_link.hpp"
#include "radio/frame_transport.hpp"
#include "radio/robot_link.hpp"

namespace rb5::radio::testing {

using SteadyClock = std::chrono::steady_clock;

inline double seconds_since(SteadyClock::time_point epoch) {
  return std::chrono::duration<double>(SteadyClock::now() - epoch).count();
}

/// Polls `condition` every 2 ms until it holds or `timeout` passes.
inline bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = SteadyClock::now() + timeout;
  while (SteadyClock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return condition();
}

/// What a test robot accepted and rejected.
struct RobotRecord {
  std::vector<Message> accepted;         ///< every authentic uplink message, in order (not joins)
  std::vector<RejectReason> rejections;  ///< of session frames (join frames are not counted)
  std::vector<std::string> rejection_errors;
};

/// The robot's loop body for one received frame: into the link, recorded; returns the reply.
inline std::optional<std::vector<std::uint8_t>> robot_take_frame(RobotLink& link,
                                                                 FrameTransport& transport,
                                                                 const ReceivedFrame& received,
                                                                 double now_s,
                                                                 RobotRecord& record) {
  auto in = link.on_frame(received.bytes, now_s, received.rssi_dbm, received.snr_db);
  const auto header = parse_frame_header(received.bytes, link.mic_bytes()).header;
  if (in.result.frame) transport.frame_authenticated();
  if (header && is_join_type(header->type)) {
    // session plumbing, not a command: the tests count commands
  } else if (in.result.frame) {
    record.accepted.push_back(in.result.frame->message);
  } else {
    record.rejections.push_back(in.result.reason);
    record.rejection_errors.push_back(in.result.error);
  }
  return std::move(in.reply);
}

/// The telemetry a test robot reports.
inline Telemetry robot_test_status() {
  Telemetry status;
  status.battery_percent = 80;
  status.battery_v = 26.4;
  status.activity = RobotActivity::exploring;
  return status;
}

class RobotSide {
 public:
  RobotSide(FrameTransport& transport, const Key128& key, RobotLinkConfig config,
            SteadyClock::time_point epoch, NonceSource nonces = random_nonce,
            EstopLatchStore* latch_store = nullptr)
      : transport_(transport), link_(key, config, latch_store, std::move(nonces)), epoch_(epoch) {}
  ~RobotSide() { stop(); }

  void start() {
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  struct Snapshot {
    TeleopOutput output;
    RobotLinkStats stats;
    std::vector<Message> accepted;         ///< every authentic uplink message, in order (not joins)
    std::vector<RejectReason> rejections;  ///< of session frames (join frames are not counted)
    std::vector<std::string> rejection_errors;
  };
  Snapshot snapshot() {
    std::lock_guard lock(mutex_);
    return {link_.output(), link_.stats(), record_.accepted, record_.rejections,
            record_.rejection_errors};
  }
  bool has_session() {
    std::lock_guard lock(mutex_);
    return link_.has_session();
  }
  void request_help(const HelpRequest& request) {
    std::lock_guard lock(mutex_);
    link_.request_help(request);
  }

 private:
  void run() {
    while (running_) {
      const auto received = transport_.receive(std::chrono::milliseconds(5));
      std::optional<std::vector<std::uint8_t>> reply;
      {
        std::lock_guard lock(mutex_);
        const double now = seconds_since(epoch_);
        if (received) reply = robot_take_frame(link_, transport_, *received, now, record_);
        link_.update(now);
      }
      if (reply) transport_.send(*reply);
      std::optional<std::vector<std::uint8_t>> frame;
      {
        std::lock_guard lock(mutex_);
        frame = link_.next_frame(seconds_since(epoch_), robot_test_status());
      }
      if (frame) transport_.send(*frame);
    }
  }

  FrameTransport& transport_;
  RobotLink link_;
  SteadyClock::time_point epoch_;
  std::mutex mutex_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  RobotRecord record_;
};

/// The base station's loop body: send what is due, then listen briefly.
inline void base_step(FrameTransport& transport, BaseLink& base, SteadyClock::time_point epoch) {
  if (auto frame = base.next_frame(seconds_since(epoch))) transport.send(*frame);
  if (auto received = transport.receive(std::chrono::milliseconds(5))) {
    auto in = base.on_frame(received->bytes, seconds_since(epoch));
    if (in.result.frame) transport.frame_authenticated();
    if (in.reply) transport.send(*in.reply);
  }
}

}  // namespace rb5::radio::testing
