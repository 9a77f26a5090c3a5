// Runs a RobotLink over a FrameTransport on its own thread, as the robot's main loop would, and
// records what it accepted and did, for the end-to-end tests.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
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
    return {link_.output(), link_.stats(), accepted_, rejections_, rejection_errors_};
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
        if (received) {
          auto in = link_.on_frame(received->bytes, now, received->rssi_dbm, received->snr_db);
          const auto header = parse_frame_header(received->bytes, link_.mic_bytes()).header;
          if (in.result.frame) transport_.frame_authenticated();
          if (header && is_join_type(header->type)) {
            // session plumbing, not a command: the tests count commands
          } else if (in.result.frame) {
            accepted_.push_back(in.result.frame->message);
          } else {
            rejections_.push_back(in.result.reason);
            rejection_errors_.push_back(in.result.error);
          }
          reply = std::move(in.reply);
        }
        link_.update(now);
      }
      if (reply) transport_.send(*reply);
      std::optional<std::vector<std::uint8_t>> frame;
      {
        std::lock_guard lock(mutex_);
        Telemetry status;
        status.battery_percent = 80;
        status.battery_v = 26.4;
        status.activity = RobotActivity::exploring;
        frame = link_.next_frame(seconds_since(epoch_), status);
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
  std::vector<Message> accepted_;
  std::vector<RejectReason> rejections_;
  std::vector<std::string> rejection_errors_;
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
