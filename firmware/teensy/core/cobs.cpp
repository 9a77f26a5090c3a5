#include "cobs.hpp"

namespace rb5::motor {

std::size_t cobs_encode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                        std::size_t capacity) {
  if (capacity < cobs_max_encoded_size(size)) return 0;
  std::size_t code_index = 0;
  std::size_t write = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < size; ++i) {
    if (in[i] == 0) {
      out[code_index] = code;
      code_index = write++;
      code = 1;
      continue;
    }
    out[write++] = in[i];
    if (++code == 0xFF) {
      out[code_index] = code;
      code_index = write++;
      code = 1;
    }
  }
  out[code_index] = code;
  return write;
}

int cobs_decode(const std::uint8_t* in, std::size_t size, std::uint8_t* out, std::size_t capacity) {
  std::size_t read = 0;
  std::size_t write = 0;
  while (read < size) {
    const std::uint8_t code = in[read++];
    if (code == 0) return -1;
    if (read + code - 1 > size) return -1;
    for (std::uint8_t i = 1; i < code; ++i) {
      if (in[read] == 0 || write >= capacity) return -1;
      out[write++] = in[read++];
    }
    // A block shorter than 254 data bytes stands for a zero, except at the very end.
    if (code != 0xFF && read < size) {
      if (write >= capacity) return -1;
      out[write++] = 0;
    }
  }
  return static_cast<int>(write);
}

}  // namespace rb5::motor
