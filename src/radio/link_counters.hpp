// The counter state of one end of the link, and its file. Without it a restart would either
// reuse send counters (rejected by the peer as replays) or, on the receiving side, lose the high
// 16 bits of the peer's counter (every frame then fails authentication once the peer is past
// 65535). Adapter code saves it; the links stay pure.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "radio/frame_counter.hpp"

namespace rb5::radio {

struct LinkCounters {
  std::uint32_t tx_next = 0;  ///< next counter this end sends with
  ReplayWindow rx;            ///< what this end accepted from the peer
};

/// Writes the state atomically (temporary file + rename, mode 0600). The send counter is saved
/// `tx_reserve` ahead: save again before the link has sent that many frames, and a crash can
/// only skip counters, never reuse one. Throws std::runtime_error naming the file.
void save_link_counters(const std::string& path, const LinkCounters& counters,
                        std::uint32_t tx_reserve = 1000);
/// nullopt when the file does not exist (first start); throws std::runtime_error naming the file
/// when it exists but cannot be read or parsed. The receive window comes back with every counter
/// up to the saved highest marked as seen (conservative: nothing older is accepted again).
std::optional<LinkCounters> load_link_counters(const std::string& path);

}  // namespace rb5::radio
