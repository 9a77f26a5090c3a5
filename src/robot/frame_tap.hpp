// A FrameTransport that forwards to another and shows every frame it received to an observer:
// what the robot heard, for a test that replays exactly those frames (a frame the robot never
// heard is no replay to it).
#pragma once

#include <functional>
#include <utility>

#include "radio/frame_transport.hpp"

namespace rb5::robot {

class FrameTap : public radio::FrameTransport {
 public:
  using Observer = std::function<void(const radio::ReceivedFrame&)>;
  /// `inner` must outlive this.
  explicit FrameTap(radio::FrameTransport& inner) : inner_(inner) {}
  /// Called (on the receiving thread) with each frame receive() returns; empty: none.
  void set_observer(Observer observer) { observer_ = std::move(observer); }

  bool send(std::span<const std::uint8_t> frame) override { return inner_.send(frame); }
  bool send_held(std::span<const std::uint8_t> frame, const Clock& clock) override {
    return inner_.send_held(frame, clock);
  }
  std::optional<radio::ReceivedFrame> receive(std::chrono::milliseconds timeout) override {
    auto frame = inner_.receive(timeout);
    if (frame && observer_) observer_(*frame);
    return frame;
  }
  void frame_authenticated() override { inner_.frame_authenticated(); }

 private:
  radio::FrameTransport& inner_;
  Observer observer_;
};

}  // namespace rb5::robot
