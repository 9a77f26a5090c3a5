// Per-boot sessions, as LoRaWAN 1.1's join does (docs/radio-protocol.md "Sessions"): the robot
// sends a JoinRequest with a fresh random nonce, the base station answers a JoinAccept with its
// own; both derive the session key from the root key and the two nonces, and both counters start
// at 0. A frame recorded in an earlier session fails authentication in every later one, so a
// restart (or a crash) replays nothing and no counter has to be saved.
//
// Keys (NIST SP 800-108 KDF in counter mode with AES-CMAC as the PRF, one 128-bit block):
//   join key    = CMAC(root, 01 | "rb5 join"    | 00 | robot id | 0080)
//   session key = CMAC(root, 01 | "rb5 session" | 00 | robot id | robot nonce | base nonce | 0080)
// The root key itself only feeds the KDF; join frames carry the join key's MIC.
#pragma once

#include <cstdint>
#include <functional>

#include "radio/cmac.hpp"

namespace rb5::radio {

Key128 derive_join_key(const Key128& root, std::uint8_t robot_id);
Key128 derive_session_key(const Key128& root, std::uint8_t robot_id, std::uint64_t robot_nonce,
                          std::uint64_t base_nonce);

/// Where nonces come from: random_nonce() on the robot and the base station; tests pass their own.
using NonceSource = std::function<std::uint64_t()>;
/// 8 bytes from OpenSSL RAND_bytes. Throws std::runtime_error if it fails.
std::uint64_t random_nonce();

}  // namespace rb5::radio
