#include "radio/frame_counter.hpp"

namespace rb5::radio {

std::uint32_t reconstruct_counter(const ReplayWindow& window, std::uint16_t low) {
  if (!window.any_accepted) return low;
  // Candidate in the same 65536 block, then shift by one block toward the reference.
  const std::int64_t reference = static_cast<std::int64_t>(window.highest) + 1;
  std::int64_t candidate = (reference & ~std::int64_t{0xFFFF}) | low;
  if (candidate - reference > 32767) candidate -= 0x10000;
  if (reference - candidate > 32768) candidate += 0x10000;
  if (candidate < 0) candidate += 0x10000;
  if (candidate > 0xFFFFFFFF) candidate -= 0x10000;
  return static_cast<std::uint32_t>(candidate);
}

CounterVerdict check_counter(const ReplayWindow& window, std::uint32_t counter) {
  if (!window.any_accepted || counter > window.highest) return CounterVerdict::fresh;
  const std::uint32_t age = window.highest - counter;
  if (age >= kReplayWindowSize) return CounterVerdict::too_old;
  return (window.seen_mask >> age) & 1u ? CounterVerdict::replay : CounterVerdict::fresh;
}

void accept_counter(ReplayWindow& window, std::uint32_t counter) {
  if (!window.any_accepted) {
    window = {true, counter, 1};
    return;
  }
  if (counter > window.highest) {
    const std::uint32_t shift = counter - window.highest;
    window.seen_mask = shift >= 64 ? 0 : window.seen_mask << shift;
    window.seen_mask |= 1;
    window.highest = counter;
  } else {
    window.seen_mask |= std::uint64_t{1} << (window.highest - counter);
  }
}

std::optional<std::uint32_t> SendCounter::take() {
  if (exhausted) return std::nullopt;
  const std::uint32_t value = next;
  if (next == 0xFFFFFFFF)
    exhausted = true;
  else
    ++next;
  return value;
}

}  // namespace rb5::radio
