// libFuzzer: the frame decoder on arbitrary bytes, session frames and join frames (join request,
// join accept, rejoin), with 4- and 8-byte MICs. Any input must give either an authentic frame or
// a rejection with a reason, never a crash or hang. Half the inputs are re-sealed with the right
// MIC so the fuzzer also reaches the payload decoder behind the authentication.
// Input: byte 0 bit 0 = reseal, bit 1 = 8-byte MIC; the rest is the frame.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "radio/frame.hpp"
#include "radio/session.hpp"

namespace {

const rb5::radio::Key128 kKey = {0x3c, 0x9a, 0x51, 0xe2, 0x07, 0xb8, 0x6d, 0xf4,
                                 0x20, 0x8e, 0xc7, 0x1b, 0x95, 0x4a, 0xd3, 0x66};
constexpr std::uint64_t kRobotNonce = 0x5a17c0de00000001ull;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rb5::radio;
  if (size == 0) return 0;
  const bool reseal = data[0] & 1;
  const std::size_t mic_bytes = (data[0] & 2) ? kUdpMicBytes : kLoraMicBytes;
  std::vector<std::uint8_t> frame(data + 1, data + size);
  const std::uint8_t robot = frame.size() > 1 ? frame[1] : 0;
  const Key128 join_key = derive_join_key(kKey, robot);
  const bool join = !frame.empty() && is_join_type(static_cast<MessageType>(frame[0] & 0x1F));
  if (reseal && frame.size() >= kHeaderBytes + mic_bytes) {
    const auto direction = (frame[0] & 0x20) ? Direction::downlink : Direction::uplink;
    const auto body = std::span<const std::uint8_t>(frame).first(frame.size() - mic_bytes);
    std::vector<std::uint8_t> mic;
    if (join) {
      // Join frames: the join key, context = the robot nonce for an accept, else 0.
      std::vector<std::uint8_t> context(8, 0);
      if ((frame[0] & 0x1F) == static_cast<std::uint8_t>(MessageType::join_accept))
        for (int i = 0; i < 8; ++i) context[i] = static_cast<std::uint8_t>(kRobotNonce >> (8 * i));
      mic = compute_mic(join_key, robot, direction, context, body, mic_bytes);
    } else {
      // Correct MIC for counter = low 16 bits (a fresh receiver window): exercises the payload.
      const std::uint32_t counter = static_cast<std::uint32_t>(frame[2] | (frame[3] << 8));
      mic = compute_mic(kKey, robot, direction, counter, body, mic_bytes);
    }
    std::copy(mic.begin(), mic.end(), frame.end() - static_cast<std::ptrdiff_t>(mic_bytes));
  }
  for (auto direction : {Direction::uplink, Direction::downlink}) {
    FrameOpener opener(kKey, robot, direction, mic_bytes);
    const OpenResult first = opener.open(frame);
    if (first.frame) {
      // An authentic frame cannot be accepted twice, and is never a join frame.
      (void)describe(first.frame->message);
      if (opener.open(frame).frame) __builtin_trap();
      if (is_join_type(message_type(first.frame->message))) __builtin_trap();
    } else if (first.error.empty()) {
      __builtin_trap();  // every rejection names what is wrong
    }
    const JoinOpenResult joined =
        open_join_frame(join_key, robot, direction, frame, kRobotNonce, mic_bytes);
    if (joined.message) {
      (void)describe(*joined.message);
      if (!is_join_type(message_type(*joined.message))) __builtin_trap();
    } else if (joined.error.empty()) {
      __builtin_trap();
    }
  }
  return 0;
}
