// The authenticated frame on air (docs/radio-protocol.md):
//   [0] version (2 bits) | direction (1 bit) | type (5 bits)
//   [1] robot id
//   [2..3] counter, low 16 bits, little-endian
//   [4..4+n) payload (size fixed by the type)
//   [last m] MIC: AES-128-CMAC(key, robot id | direction | context | bytes 0..4+n), first m bytes;
//            context = the full 32-bit counter (session frames, session key) or the robot's
//            nonce (join frames, join key: session.hpp). m = 4 on LoRa, 8 on UDP (config).
// A drive command is 4 + 2 + 4 = 10 bytes on LoRa, 14 on UDP.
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
/// MIC lengths: LoRa's few frames per second make 4 bytes enough (a forgery in ~34 years at the
/// bad-MIC rate limit); over UDP a host can try millions per second: 8 bytes at least.
inline constexpr std::size_t kLoraMicBytes = 4;
inline constexpr std::size_t kUdpMicBytes = 8;
inline constexpr std::size_t kMaxMicBytes = 16;
inline constexpr std::size_t kMicBytes = kLoraMicBytes;  ///< the default where none is given
inline constexpr std::size_t kMinFrameBytes = kHeaderBytes + kLoraMicBytes;
/// A receiver refuses an authentic frame whose counter is more than this above the highest it
/// accepted (LoRaWAN's MAX_FCNT_GAP): one far-ahead frame must not push the window past every
/// later one. Past the gap the two ends resynchronise by joining again (a new session).
inline constexpr std::uint32_t kDefaultMaxCounterGap = 16384;

/// Empty when mic_bytes is in 4..16, else what is wrong.
std::string validate_mic_bytes(std::size_t mic_bytes);

struct FrameHeader {
  Direction direction = Direction::uplink;
  MessageType type = MessageType::drive;
  std::uint8_t robot_id = 0;
  std::uint16_t counter_low = 0;
};

/// Frame size on air for a message type (header + payload + MIC).
std::size_t frame_size(MessageType type, std::size_t mic_bytes = kMicBytes);

/// Structural checks only (no key): length, version, type, direction, payload size.
struct HeaderResult {
  std::optional<FrameHeader> header;
  std::string error;
};
HeaderResult parse_frame_header(std::span<const std::uint8_t> frame,
                                std::size_t mic_bytes = kMicBytes);

/// The first mic_bytes of the CMAC over robot id | direction | context | header_and_payload.
std::vector<std::uint8_t> compute_mic(const Key128& key, std::uint8_t robot_id, Direction direction,
                                      std::span<const std::uint8_t> context,
                                      std::span<const std::uint8_t> header_and_payload,
                                      std::size_t mic_bytes);
/// Session frames: the context is the full counter, little-endian.
std::vector<std::uint8_t> compute_mic(const Key128& key, std::uint8_t robot_id, Direction direction,
                                      std::uint32_t counter,
                                      std::span<const std::uint8_t> header_and_payload,
                                      std::size_t mic_bytes = kMicBytes);

/// Builds a session frame. Throws std::invalid_argument when the message does not fit its
/// encoding, travels the other way or is a join type.
std::vector<std::uint8_t> seal_frame(const Key128& key, std::uint8_t robot_id, Direction direction,
                                     std::uint32_t counter, const Message& message,
                                     std::size_t mic_bytes = kMicBytes);
/// Builds a join frame (JoinRequest, JoinAccept, Rejoin) with the join key: counter field 0,
/// MIC context = the robot nonce the frame belongs to (JoinAccept) or 0 (the others).
std::vector<std::uint8_t> seal_join_frame(const Key128& join_key, std::uint8_t robot_id,
                                          const Message& message, std::uint64_t robot_nonce,
                                          std::size_t mic_bytes);
/// Checks a join frame; nullopt when the structure or the MIC is wrong (error says which).
struct JoinOpenResult {
  std::optional<Message> message;
  std::string error;
};
JoinOpenResult open_join_frame(const Key128& join_key, std::uint8_t robot_id, Direction incoming,
                               std::span<const std::uint8_t> frame, std::uint64_t robot_nonce,
                               std::size_t mic_bytes);

enum class RejectReason {
  malformed,        ///< too short/long, bad version, unknown type, wrong payload size
  wrong_direction,  ///< e.g. a telemetry frame arriving at the robot
  wrong_robot,      ///< addressed to another robot id
  bad_mic,          ///< tampered, or another key
  replay,           ///< counter already accepted
  too_old,          ///< counter below the replay window
  bad_payload,      ///< authentic but a field is out of range
  counter_jump,     ///< authentic but more than max_counter_gap ahead: resynchronise (rejoin)
  no_session,       ///< no session yet (the robot is joining): only join frames count
  rate_limited,     ///< dropped unverified: too many bad MICs recently (forgery_guard.hpp)
  stale_join,       ///< a join frame that belongs to no join in progress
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
  FrameOpener(const Key128& key, std::uint8_t robot_id, Direction incoming,
              std::size_t mic_bytes = kMicBytes,
              std::uint32_t max_counter_gap = kDefaultMaxCounterGap)
      : key_(key),
        robot_id_(robot_id),
        incoming_(incoming),
        mic_bytes_(mic_bytes),
        max_counter_gap_(max_counter_gap) {}
  OpenResult open(std::span<const std::uint8_t> frame);
  const ReplayWindow& window() const { return window_; }
  void restore_window(const ReplayWindow& window) { window_ = window; }
  /// Frames skipped by counter gaps since start (a lost-frame estimate for link statistics).
  std::uint64_t lost_frames() const { return lost_frames_; }

 private:
  Key128 key_;
  std::uint8_t robot_id_;
  Direction incoming_;
  std::size_t mic_bytes_;
  std::uint32_t max_counter_gap_;
  ReplayWindow window_;
  std::uint64_t lost_frames_ = 0;
};

/// Seals frames for one robot and one direction with a fresh counter each.
class FrameSealer {
 public:
  FrameSealer(const Key128& key, std::uint8_t robot_id, Direction outgoing,
              std::uint32_t first_counter = 0, std::size_t mic_bytes = kMicBytes)
      : key_(key),
        robot_id_(robot_id),
        outgoing_(outgoing),
        mic_bytes_(mic_bytes),
        counter_{first_counter} {}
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
  std::size_t mic_bytes_;
  SendCounter counter_;
};

std::string to_hex(std::span<const std::uint8_t> bytes);
/// Parses hex digits (whitespace ignored); nullopt on an odd count or a non-hex character.
std::optional<std::vector<std::uint8_t>> from_hex(std::string_view text);

}  // namespace rb5::radio
