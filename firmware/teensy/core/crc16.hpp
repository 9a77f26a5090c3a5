// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor): check value
// 0x29B1 for "123456789". Bitwise: 54-byte frames do not justify a 512-byte table in RAM.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rb5::motor {

constexpr std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t size,
                                    std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (data[i] << 8));
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u)
                            : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

}  // namespace rb5::motor
