// Consistent Overhead Byte Stuffing (Cheshire & Baker 1999): the encoded frame has no 0x00, so
// 0x00 delimits frames and a receiver resynchronises at the next delimiter after any error.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rb5::motor {

/// Worst-case encoded size of `size` bytes (one overhead byte per 254, at least one).
constexpr std::size_t cobs_max_encoded_size(std::size_t size) {
  return size + size / 254 + 1;
}

/// Encodes `size` bytes into `out` (no delimiter). Returns the encoded length, 0 if `capacity`
/// is too small.
std::size_t cobs_encode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                        std::size_t capacity);

/// Decodes one encoded frame (delimiter excluded) into `out`. Returns the decoded length, or
/// -1 if the input is not valid COBS (a 0x00 inside, a code byte pointing past the end) or
/// `capacity` is too small.
int cobs_decode(const std::uint8_t* in, std::size_t size, std::uint8_t* out, std::size_t capacity);

}  // namespace rb5::motor
