#include "radio/frame.hpp"

#include <algorithm>
#include <stdexcept>

namespace rb5::radio {

std::size_t frame_size(MessageType type) {
  return kHeaderBytes + payload_size(static_cast<std::uint8_t>(type)).value_or(0) + kMicBytes;
}

HeaderResult parse_frame_header(std::span<const std::uint8_t> frame) {
  if (frame.size() < kMinFrameBytes)
    return {std::nullopt, "frame is " + std::to_string(frame.size()) +
                              " bytes, shorter than the 8-byte minimum (header + MIC)"};
  const unsigned version = frame[0] >> 6;
  if (version != kProtocolVersion)
    return {std::nullopt, "protocol version " + std::to_string(version) + ", expected " +
                              std::to_string(kProtocolVersion)};
  const std::uint8_t type_value = frame[0] & 0x1F;
  const auto size = payload_size(type_value);
  if (!size) return {std::nullopt, "unknown message type " + std::to_string(type_value)};
  FrameHeader header;
  header.type = static_cast<MessageType>(type_value);
  header.direction = (frame[0] & 0x20) ? Direction::downlink : Direction::uplink;
  header.robot_id = frame[1];
  header.counter_low = static_cast<std::uint16_t>(frame[2] | (frame[3] << 8));
  if (const auto d = message_direction(header.type); d && *d != header.direction)
    return {std::nullopt, std::string(to_string(header.type)) + " frame marked " +
                              (header.direction == Direction::uplink ? "uplink" : "downlink") +
                              ", but that type only travels the other way"};
  const std::size_t expected = kHeaderBytes + *size + kMicBytes;
  if (frame.size() != expected)
    return {std::nullopt, std::string(to_string(header.type)) + " frame is " +
                              std::to_string(frame.size()) + " bytes, expected " +
                              std::to_string(expected)};
  return {header, {}};
}

std::array<std::uint8_t, kMicBytes> compute_mic(const Key128& key, std::uint8_t robot_id,
                                                Direction direction, std::uint32_t counter,
                                                std::span<const std::uint8_t> header_and_payload) {
  std::vector<std::uint8_t> block;
  block.reserve(6 + header_and_payload.size());
  block.push_back(robot_id);
  block.push_back(static_cast<std::uint8_t>(direction));
  for (int i = 0; i < 4; ++i) block.push_back(static_cast<std::uint8_t>(counter >> (8 * i)));
  block.insert(block.end(), header_and_payload.begin(), header_and_payload.end());
  const Cmac128 tag = aes128_cmac(key, block);
  std::array<std::uint8_t, kMicBytes> mic{};
  std::copy_n(tag.begin(), kMicBytes, mic.begin());
  return mic;
}

std::vector<std::uint8_t> seal_frame(const Key128& key, std::uint8_t robot_id, Direction direction,
                                     std::uint32_t counter, const Message& message) {
  if (auto error = validate_message(message); !error.empty()) throw std::invalid_argument(error);
  const MessageType type = message_type(message);
  if (const auto d = message_direction(type); d && *d != direction)
    throw std::invalid_argument(std::string(to_string(type)) + " cannot travel this direction");
  std::vector<std::uint8_t> frame;
  frame.push_back(static_cast<std::uint8_t>((kProtocolVersion << 6) |
                                            (direction == Direction::downlink ? 0x20 : 0) |
                                            static_cast<std::uint8_t>(type)));
  frame.push_back(robot_id);
  frame.push_back(static_cast<std::uint8_t>(counter & 0xFF));
  frame.push_back(static_cast<std::uint8_t>((counter >> 8) & 0xFF));
  const auto payload = encode_payload(message);
  frame.insert(frame.end(), payload.begin(), payload.end());
  const auto mic = compute_mic(key, robot_id, direction, counter, frame);
  frame.insert(frame.end(), mic.begin(), mic.end());
  return frame;
}

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::malformed:
      return "malformed";
    case RejectReason::wrong_direction:
      return "wrong_direction";
    case RejectReason::wrong_robot:
      return "wrong_robot";
    case RejectReason::bad_mic:
      return "bad_mic";
    case RejectReason::replay:
      return "replay";
    case RejectReason::too_old:
      return "too_old";
    case RejectReason::bad_payload:
      return "bad_payload";
  }
  return "unknown";
}

OpenResult FrameOpener::open(std::span<const std::uint8_t> frame) {
  auto reject = [](RejectReason reason, std::string error) {
    return OpenResult{std::nullopt, reason, std::move(error)};
  };
  const HeaderResult parsed = parse_frame_header(frame);
  if (!parsed.header) return reject(RejectReason::malformed, parsed.error);
  const FrameHeader& header = *parsed.header;
  if (header.direction != incoming_)
    return reject(RejectReason::wrong_direction,
                  std::string("frame travels ") +
                      (header.direction == Direction::uplink ? "uplink" : "downlink") +
                      ", this receiver takes only " +
                      (incoming_ == Direction::uplink ? "uplink" : "downlink"));
  if (header.robot_id != robot_id_)
    return reject(RejectReason::wrong_robot, "frame is for robot " +
                                                 std::to_string(header.robot_id) +
                                                 ", this is robot " + std::to_string(robot_id_));
  const std::uint32_t counter = reconstruct_counter(window_, header.counter_low);
  const auto body = frame.first(frame.size() - kMicBytes);
  const auto mic = compute_mic(key_, robot_id_, incoming_, counter, body);
  if (!tags_equal(mic, frame.last(kMicBytes)))
    return reject(RejectReason::bad_mic,
                  "authentication failed: MIC does not match (tampered frame, wrong key, or a "
                  "counter more than 32768 away)");
  switch (check_counter(window_, counter)) {
    case CounterVerdict::replay:
      return reject(RejectReason::replay,
                    "replayed frame: counter " + std::to_string(counter) + " was already accepted");
    case CounterVerdict::too_old:
      return reject(RejectReason::too_old, "old counter " + std::to_string(counter) +
                                               " is below the replay window (highest " +
                                               std::to_string(window_.highest) + ")");
    case CounterVerdict::fresh:
      break;
  }
  PayloadResult payload =
      decode_payload(header.type, frame.subspan(kHeaderBytes, body.size() - kHeaderBytes));
  if (!payload.message) return reject(RejectReason::bad_payload, payload.error);
  if (window_.any_accepted && counter > window_.highest)
    lost_frames_ += counter - window_.highest - 1;
  accept_counter(window_, counter);
  return {OpenedFrame{header, counter, std::move(*payload.message)}, RejectReason::malformed, {}};
}

std::optional<std::vector<std::uint8_t>> FrameSealer::seal(const Message& message,
                                                           std::uint32_t* counter_used) {
  // Validate before taking a counter so a bad message does not burn one.
  if (auto error = validate_message(message); !error.empty()) throw std::invalid_argument(error);
  const auto counter = counter_.take();
  if (!counter) return std::nullopt;
  if (counter_used) *counter_used = *counter;
  return seal_frame(key_, robot_id_, outgoing_, *counter, message);
}

std::string to_hex(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (std::uint8_t b : bytes) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xF]);
  }
  return out;
}

std::optional<std::vector<std::uint8_t>> from_hex(std::string_view text) {
  auto value = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::vector<std::uint8_t> out;
  int high = -1;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') continue;
    const int v = value(c);
    if (v < 0) return std::nullopt;
    if (high < 0) {
      high = v;
    } else {
      out.push_back(static_cast<std::uint8_t>(high * 16 + v));
      high = -1;
    }
  }
  if (high >= 0) return std::nullopt;
  return out;
}

}  // namespace rb5::radio
