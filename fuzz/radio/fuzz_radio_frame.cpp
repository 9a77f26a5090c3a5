// libFuzzer: the frame decoder on arbitrary bytes. Any input must give either an authentic
// frame or a rejection with a reason, never a crash or hang. Half the inputs are re-sealed with
// the right MIC so the fuzzer also reaches the payload decoder behind the authentication.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "radio/frame.hpp"

namespace {

const rb5::radio::Key128 kKey = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77,
                                 0x88, 0x99, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rb5::radio;
  if (size == 0) return 0;
  const bool reseal = data[0] & 1;
  std::vector<std::uint8_t> frame(data + 1, data + size);
  if (reseal && frame.size() >= kMinFrameBytes) {
    // Correct MIC for counter = low 16 bits (a fresh receiver window): exercises the payload.
    const std::uint8_t robot = frame[1];
    const auto direction = (frame[0] & 0x20) ? Direction::downlink : Direction::uplink;
    const std::uint32_t counter = static_cast<std::uint32_t>(frame[2] | (frame[3] << 8));
    const auto body = std::span<const std::uint8_t>(frame).first(frame.size() - kMicBytes);
    const auto mic = compute_mic(kKey, robot, direction, counter, body);
    std::copy(mic.begin(), mic.end(), frame.end() - kMicBytes);
  }
  for (auto direction : {Direction::uplink, Direction::downlink}) {
    FrameOpener opener(kKey, frame.size() > 1 ? frame[1] : 0, direction);
    const OpenResult first = opener.open(frame);
    if (first.frame) {
      // An authentic frame cannot be accepted twice.
      (void)describe(first.frame->message);
      if (opener.open(frame).frame) __builtin_trap();
    } else if (first.error.empty()) {
      __builtin_trap();  // every rejection names what is wrong
    }
  }
  return 0;
}
