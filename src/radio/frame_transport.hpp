// What the link needs from a radio: send one frame, receive one frame. Implemented by the
// RN2903 driver (LoRa) and by UdpTransport (Wi-Fi), so the base station can use either.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/clock.hpp"

namespace rb5::radio {

struct ReceivedFrame {
  std::vector<std::uint8_t> bytes;
  std::optional<int> rssi_dbm;  ///< LoRa only
  std::optional<int> snr_db;    ///< LoRa only
};

class FrameTransport {
 public:
  virtual ~FrameTransport() = default;
  /// Sends one frame; false when the radio failed to send it (the caller's retry logic decides).
  virtual bool send(std::span<const std::uint8_t> frame) = 0;
  /// send() for a caller that holds `clock` (Clock::hold) and wants it held again on return: a
  /// transport that waits in `clock`'s time (a radio's time on air) lifts the hold only for that
  /// wait, so that the serial exchange before it takes no simulated time. This default lifts it
  /// for the whole send.
  virtual bool send_held(std::span<const std::uint8_t> frame, const Clock& clock) {
    clock.release();
    const bool sent = send(frame);
    clock.hold();
    return sent;
  }
  /// Waits up to `timeout` for one frame.
  virtual std::optional<ReceivedFrame> receive(std::chrono::milliseconds timeout) = 0;
  /// The link verified the frame receive() returned last: a transport with addresses (UDP)
  /// answers its sender from now on. Radio broadcasts have nothing to do.
  virtual void frame_authenticated() {}
};

}  // namespace rb5::radio
