#include "radio/frame.hpp"

#include <algorithm>
#include <stdexcept>

namespace rb5::radio {

std::string validate_mic_bytes(std::size_t mic_bytes) {
  if (mic_bytes >= kLoraMicBytes && mic_bytes <= kMaxMicBytes) return {};
  return "MIC length " + std::to_string(mic_bytes) + " bytes is outside 4..16";
}

std::size_t frame_size(MessageType type, std::size_t mic_bytes) {
  return kHeaderBytes + payload_size(static_cast<std::uint8_t>(type)).value_or(0) + mic_bytes;
}

HeaderResult parse_frame_header(std::span<const std::uint8_t> frame, std::size_t mic_bytes) {
  if (frame.size() < kHeaderBytes + mic_bytes)
    return {std::nullopt, "frame is " + std::to_string(frame.size()) + " bytes, shorter than the " +
                              std::to_string(kHeaderBytes + mic_bytes) +
                              "-byte minimum (header + MIC)"};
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
  const std::size_t expected = kHeaderBytes + *size + mic_bytes;
  if (frame.size() != expected)
    return {std::nullopt, std::string(to_string(header.type)) + " frame is " +
                              std::to_string(frame.size()) + " bytes, expected " +
                              std::to_string(expected)};
  return {header, {}};
}

std::vector<std::uint8_t> compute_mic(const Key128& key, std::uint8_t robot_id, Direction direction,
                                      std::span<const std::uint8_t> context,
                                      std::span<const std::uint8_t> header_and_payload,
                                      std::size_t mic_bytes) {
  std::vector<std::uint8_t> block;
  block.reserve(2 + context.size() + header_and_payload.size());
  block.push_back(robot_id);
  block.push_back(static_cast<std::uint8_t>(direction));
  block.insert(block.end(), context.begin(), context.end());
  block.insert(block.end(), header_and_payload.begin(), header_and_payload.end());
  const Cmac128 tag = aes128_cmac(key, block);
  return {tag.begin(), tag.begin() + static_cast<std::ptrdiff_t>(std::min(mic_bytes, tag.size()))};
}

std::vector<std::uint8_t> compute_mic(const Key128& key, std::uint8_t robot_id, Direction direction,
                                      std::uint32_t counter,
                                      std::span<const std::uint8_t> header_and_payload,
                                      std::size_t mic_bytes) {
  std::array<std::uint8_t, 4> context{};
  for (int i = 0; i < 4; ++i) context[static_cast<std::size_t>(i)] = (counter >> (8 * i)) & 0xFF;
  return compute_mic(key, robot_id, direction, context, header_and_payload, mic_bytes);
}

namespace {

std::array<std::uint8_t, 8> nonce_bytes(std::uint64_t nonce) {
  std::array<std::uint8_t, 8> out{};
  for (std::size_t i = 0; i < 8; ++i) out[i] = static_cast<std::uint8_t>(nonce >> (8 * i));
  return out;
}

/// Header and payload of any frame; the caller appends the MIC.
std::vector<std::uint8_t> frame_body(std::uint8_t robot_id, Direction direction,
                                     std::uint32_t counter, const Message& message,
                                     std::size_t mic_bytes) {
  if (auto error = validate_message(message); !error.empty()) throw std::invalid_argument(error);
  if (auto error = validate_mic_bytes(mic_bytes); !error.empty())
    throw std::invalid_argument(error);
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
  return frame;
}

}  // namespace

std::vector<std::uint8_t> seal_frame(const Key128& key, std::uint8_t robot_id, Direction direction,
                                     std::uint32_t counter, const Message& message,
                                     std::size_t mic_bytes) {
  if (is_join_type(message_type(message)))
    throw std::invalid_argument("join frames are sealed with seal_join_frame (the join key)");
  auto frame = frame_body(robot_id, direction, counter, message, mic_bytes);
  const auto mic = compute_mic(key, robot_id, direction, counter, frame, mic_bytes);
  frame.insert(frame.end(), mic.begin(), mic.end());
  return frame;
}

std::vector<std::uint8_t> seal_join_frame(const Key128& join_key, std::uint8_t robot_id,
                                          const Message& message, std::uint64_t robot_nonce,
                                          std::size_t mic_bytes) {
  const MessageType type = message_type(message);
  if (!is_join_type(type))
    throw std::invalid_argument(std::string(to_string(type)) + " is not a join frame");
  const Direction direction = *message_direction(type);
  auto frame = frame_body(robot_id, direction, 0, message, mic_bytes);
  const auto context = nonce_bytes(type == MessageType::join_accept ? robot_nonce : 0);
  const auto mic = compute_mic(join_key, robot_id, direction, context, frame, mic_bytes);
  frame.insert(frame.end(), mic.begin(), mic.end());
  return frame;
}

JoinOpenResult open_join_frame(const Key128& join_key, std::uint8_t robot_id, Direction incoming,
                               std::span<const std::uint8_t> frame, std::uint64_t robot_nonce,
                               std::size_t mic_bytes) {
  const HeaderResult parsed = parse_frame_header(frame, mic_bytes);
  if (!parsed.header) return {std::nullopt, parsed.error};
  const FrameHeader& header = *parsed.header;
  if (!is_join_type(header.type))
    return {std::nullopt, std::string(to_string(header.type)) + " is not a join frame"};
  if (header.direction != incoming || header.robot_id != robot_id || header.counter_low != 0)
    return {std::nullopt, "join frame for another robot or direction, or with a counter"};
  const auto body = frame.first(frame.size() - mic_bytes);
  const auto context = nonce_bytes(header.type == MessageType::join_accept ? robot_nonce : 0);
  const auto mic = compute_mic(join_key, robot_id, incoming, context, body, mic_bytes);
  if (!tags_equal(mic, frame.last(mic_bytes)))
    return {std::nullopt,
            "join frame authentication failed: MIC does not match (wrong key, tampered, or an "
            "accept for another join)"};
  PayloadResult payload =
      decode_payload(header.type, frame.subspan(kHeaderBytes, body.size() - kHeaderBytes));
  if (!payload.message) return {std::nullopt, payload.error};
  return {std::move(payload.message), {}};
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
    case RejectReason::counter_jump:
      return "counter_jump";
    case RejectReason::no_session:
      return "no_session";
    case RejectReason::rate_limited:
      return "rate_limited";
    case RejectReason::stale_join:
      return "stale_join";
  }
  return "unknown";
}

OpenResult FrameOpener::open(std::span<const std::uint8_t> frame) {
  auto reject = [](RejectReason reason, std::string error) {
    return OpenResult{std::nullopt, reason, std::move(error)};
  };
  const HeaderResult parsed = parse_frame_header(frame, mic_bytes_);
  if (!parsed.header) return reject(RejectReason::malformed, parsed.error);
  const FrameHeader& header = *parsed.header;
  if (is_join_type(header.type))
    return reject(RejectReason::malformed,
                  std::string(to_string(header.type)) + " is a join frame, not a session frame");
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
  const auto body = frame.first(frame.size() - mic_bytes_);
  const auto mic = compute_mic(key_, robot_id_, incoming_, counter, body, mic_bytes_);
  if (!tags_equal(mic, frame.last(mic_bytes_)))
    return reject(RejectReason::bad_mic,
                  "authentication failed: MIC does not match (tampered frame, wrong key or "
                  "session, or a counter more than 32768 away)");
  // Counters start at 0 in every session, so a fresh window measures the gap from -1.
  const std::int64_t reference = window_.any_accepted ? std::int64_t{window_.highest} : -1;
  if (std::int64_t{counter} - reference > std::int64_t{max_counter_gap_})
    return reject(RejectReason::counter_jump,
                  "counter " + std::to_string(counter) + " is more than " +
                      std::to_string(max_counter_gap_) + " above the highest accepted (" +
                      (window_.any_accepted ? std::to_string(window_.highest) : "none") +
                      "): refused; the link resynchronises by joining again");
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
  return seal_frame(key_, robot_id_, outgoing_, *counter, message, mic_bytes_);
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
