// The authenticated frame on air (docs/radio-protocol.md):
//   [0] version (2 bits) | direction (1 bit) | type (5 bits)
//   [1] robot id
//   [2..3] counter, low 16 bits, little-endian
//   [4..4+n) payload (size fixed by the type)
//   [last 4] MIC: AES-128-CMAC(key, robot id | direction | full 32-bit counter | bytes 0..4+n),
//            first 4 bytes
// A drive command is 4 + 2 + 4 = 10 bytes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "radio/cmac.hpp"
#include "radio/frame_counter.hpp"
#include "radio/messages.hpp"

namespace rb5::radio {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kMicBytes = 4;
inline constexpr std::size_t kMinFrameBytes = kHeaderBytes + kMicBytes;

struct FrameHeader {
  Direction direction = Direction::uplink;
  MessageType type = MessageType::drive;
  std::uint8_t robot_id = 0;
  std::uint16_t counter_low = 0;
};

/// Frame size on air for a message type (header + payload + MIC).
std::size_t frame_size(MessageType type);

/// Structural checks only (no key): length, version, type, direction, payload size.
struct HeaderResult {
  std::optional<FrameHeader> header;
  std::string error;
};
HeaderResult parse_frame_header(std::span<const std::uint8_t> frame);

std::array<std::uint8_t, kMicBytes> compute_mic(const Key128& key, std::uint8_t robot_id,
                                                Direction direction, std::uint32_t counter,
                                                std::span<const std::uint8_t> header_and_payload);

/// Builds a frame. Throws std::invalid_argument when the message does not fit its encoding or
/// travels the other way.
std::vector<std::uint8_t> seal_frame(const Key128& key, std::uint8_t robot_id, Direction direction,
                                     std::uint32_t counter, const Message& message);

enum class RejectReason {
  malformed,        ///< too short/long, bad version, unknown type, wrong payload size
  wrong_direction,  ///< e.g. a telemetry frame arriving at the robot
  wrong_robot,      ///< addressed to another robot id
  bad_mic,          ///< tampered, or another key
  replay,           ///< counter already accepted
  too_old,          ///< counter below the replay window
  bad_payload,      ///< authentic but a field is out of range
};
const char* to_string(RejectReason reason);

struct OpenedFrame {
  FrameHeader header;
  std::uint32_t counter = 0;  ///< reconstructed full counter
  Message message;
};
struct OpenResult {
  std::optional<OpenedFrame> frame;
  RejectReason reason = RejectReason::malformed;
  std::string error;  ///< names what is wrong when frame is empty
};

/// Verifies frames for one robot and one direction and keeps the replay window. Pure: no I/O.
class FrameOpener {
 public:
  FrameOpener(const Key128& key, std::uint8_t robot_id, Direction incoming)
      : key_(key), robot_id_(robot_id), incoming_(incoming) {}
  OpenResult open(std::span<const std::uint8_t> frame);
  const ReplayWindow& window() const { return window_; }
  void restore_window(const ReplayWindow& window) { window_ = window; }
  /// Frames skipped by counter gaps since start (a lost-frame estimate for link statistics).
  std::uint64_t lost_frames() const { return lost_frames_; }

 private:
  Key128 key_;
  std::uint8_t robot_id_;
  Direction incoming_;
  ReplayWindow window_;
  std::uint64_t lost_frames_ = 0;
};

/// Seals frames for one robot and one direction with a fresh counter each.
class FrameSealer {
 public:
  FrameSealer(const Key128& key, std::uint8_t robot_id, Direction outgoing,
              std::uint32_t first_counter = 0)
      : key_(key), robot_id_(robot_id), outgoing_(outgoing), counter_{first_counter} {}
  /// nullopt once the counter is exhausted (re-key). Throws like seal_frame on a bad message.
  std::optional<std::vector<std::uint8_t>> seal(const Message& message,
                                                std::uint32_t* counter_used = nullptr);
  std::uint32_t next_counter() const { return counter_.next; }
  /// After a restart: continue from a saved counter (never moves backwards).
  void advance_counter_to(std::uint32_t next) {
    if (next > counter_.next) counter_.next = next;
  }

 private:
  Key128 key_;
  std::uint8_t robot_id_;
  Direction outgoing_;
  SendCounter counter_;
};

std::string to_hex(std::span<const std::uint8_t> bytes);
/// Parses hex digits (whitespace ignored); nullopt on an odd count or a non-hex character.
std::optional<std::vector<std::uint8_t>> from_hex(std::string_view text);

}  // namespace rb5::radio
