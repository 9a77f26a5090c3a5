// Message counters as LoRaWAN keeps them: 32 bits per direction, only the low 16 bits on air,
// the receiver reconstructs the rest from the highest counter it accepted. A 64-entry window
// accepts frames that arrive out of order once each and rejects replays and old counters.
#pragma once

#include <cstdint>
#include <optional>

namespace rb5::radio {

struct ReplayWindow {
  bool any_accepted = false;    ///< false until the first authentic frame
  std::uint32_t highest = 0;    ///< highest accepted full counter
  std::uint64_t seen_mask = 0;  ///< bit i set: counter highest - i was accepted
};

inline constexpr std::uint32_t kReplayWindowSize = 64;

/// The full counter whose low 16 bits are `low` and which lies nearest above `window.highest`
/// (within -32768..+32767 of it; a fresh window takes the high bits as zero).
std::uint32_t reconstruct_counter(const ReplayWindow& window, std::uint16_t low);

enum class CounterVerdict { fresh, replay, too_old };
CounterVerdict check_counter(const ReplayWindow& window, std::uint32_t counter);
/// Records an authentic fresh counter. Precondition: check_counter() returned fresh.
void accept_counter(ReplayWindow& window, std::uint32_t counter);

/// The sending side: the next counter to use, refusing to wrap (a wrapped counter would reuse
/// MIC inputs: re-key before 2^32 frames).
struct SendCounter {
  std::uint32_t next = 0;
  bool exhausted = false;
  std::optional<std::uint32_t> take();
};

}  // namespace rb5::radio
