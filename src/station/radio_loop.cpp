#include "station/radio_loop.hpp"

#include <algorithm>
#include <stdexcept>

namespace rb5::station {

RadioLoop::RadioLoop(Station& station, std::mutex& mutex, std::vector<RadioRoute> routes,
                     Clock now_s, std::chrono::milliseconds receive_wait)
    : station_(station),
      mutex_(mutex),
      routes_(std::move(routes)),
      now_s_(std::move(now_s)),
      receive_wait_(receive_wait) {
  for (const auto& route : routes_) {
    if (!route.transport) throw std::invalid_argument("radio loop: a route without a transport");
    for (std::size_t i : route.robots)
      if (i >= station_.robot_count())
        throw std::invalid_argument("radio loop: robot index " + std::to_string(i) +
                                    " is not configured");
  }
}

void RadioLoop::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_) step();
  });
}

void RadioLoop::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void RadioLoop::send(radio::FrameTransport& transport, const std::vector<std::uint8_t>& frame) {
  if (transport.send(frame))
    ++stats_.frames_sent;
  else
    ++stats_.send_failures;  // the links' retries decide; a lost drive frame is superseded
}

void RadioLoop::step() {
  for (auto& route : routes_) {
    for (std::size_t index : route.robots) {
      std::optional<std::vector<std::uint8_t>> frame;
      {
        std::lock_guard lock(mutex_);
        frame = station_.next_frame(index, now_s_());
      }
      if (frame) send(*route.transport, *frame);
    }
    auto received = route.transport->receive(receive_wait_);
    if (received) {
      ++stats_.frames_received;
      // Byte 1 is the robot id (frame.hpp); a frame too short for it or for a robot not on
      // this route is nobody's.
      std::optional<std::size_t> index;
      if (received->bytes.size() >= 2) {
        std::lock_guard lock(mutex_);
        index = station_.index_of(received->bytes[1]);
      }
      if (!index ||
          std::find(route.robots.begin(), route.robots.end(), *index) == route.robots.end()) {
        ++stats_.unknown_robot;
      } else {
        Station::FrameResult result;
        {
          std::lock_guard lock(mutex_);
          result = station_.on_frame(*index, *received, now_s_());
        }
        if (result.authentic) route.transport->frame_authenticated();
        if (result.reply) send(*route.transport, *result.reply);
      }
    }
  }
  std::lock_guard lock(mutex_);
  station_.tick(now_s_());
}

}  // namespace rb5::station
