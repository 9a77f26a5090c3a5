// The station's radio adapter: a thread that moves frames between the Station's links and the
// transports (one RN2903 shared by every robot, frames routed by the robot id in byte 1; or one
// UDP socket per robot), and ticks the station's timeouts. Everything it touches in the Station
// is under the shared mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "radio/frame_transport.hpp"
#include "station/station.hpp"

namespace rb5::station {

/// A transport and the robots (Station indices) whose frames travel over it.
struct RadioRoute {
  radio::FrameTransport* transport = nullptr;
  std::vector<std::size_t> robots;
};

struct RadioLoopStats {
  std::atomic<long> frames_sent{0};
  std::atomic<long> frames_received{0};
  std::atomic<long> send_failures{0};
  std::atomic<long> unknown_robot{0};  ///< frames for a robot id not on that route
};

class RadioLoop {
 public:
  using Clock = std::function<double()>;
  /// `receive_wait`: how long each pass listens on each transport.
  RadioLoop(Station& station, std::mutex& mutex, std::vector<RadioRoute> routes, Clock now_s,
            std::chrono::milliseconds receive_wait = std::chrono::milliseconds(5));
  ~RadioLoop() { stop(); }
  RadioLoop(const RadioLoop&) = delete;
  RadioLoop& operator=(const RadioLoop&) = delete;

  void start();
  void stop();
  /// One pass (send what is due, listen, tick); start() runs it in a loop on a thread.
  void step();
  const RadioLoopStats& stats() const { return stats_; }

 private:
  void send(radio::FrameTransport& transport, const std::vector<std::uint8_t>& frame);
  Station& station_;
  std::mutex& mutex_;
  std::vector<RadioRoute> routes_;
  Clock now_s_;
  std::chrono::milliseconds receive_wait_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  RadioLoopStats stats_;
};

}  // namespace rb5::station
