// LoRa modulation settings shared by the airtime formula, the RN2903 driver and the emulator.
#pragma once

#include <cstdint>
#include <string>

namespace rb5::radio {

struct LoraParams {
  int spreading_factor = 7;                  ///< 7..12 (RN2903: sf7..sf12)
  int bandwidth_khz = 125;                   ///< 125, 250 or 500
  int coding_rate_denominator = 5;           ///< 4/5..4/8 -> 5..8
  int preamble_symbols = 8;                  ///< RN2903 `radio set prlen`
  bool explicit_header = true;               ///< the RN2903 always sends the explicit header
  bool crc_on = true;                        ///< `radio set crc on`
  std::uint32_t frequency_hz = 915'000'000;  ///< US915: 902..928 MHz
  int tx_power_dbm = 14;                     ///< RN2903 `radio set pwr` (2..20)
  std::uint8_t sync_word = 0x12;             ///< private-network sync word (`radio set sync 12`)

  /// "4/5" .. "4/8".
  std::string coding_rate_text() const { return "4/" + std::to_string(coding_rate_denominator); }
  /// Empty when valid, else what is wrong ("spreading factor 13 is outside 7..12").
  std::string validate() const;
};

}  // namespace rb5::radio
