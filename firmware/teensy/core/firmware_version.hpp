// Reported in every STATUS frame.
#pragma once

#include <cstdint>

namespace rb5::motor {

constexpr std::uint8_t kFirmwareMajor = 0;
constexpr std::uint8_t kFirmwareMinor = 2;
constexpr std::uint8_t kFirmwarePatch = 0;

}  // namespace rb5::motor
