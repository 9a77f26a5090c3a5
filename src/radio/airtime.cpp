#include "radio/airtime.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::radio {

std::string LoraParams::validate() const {
  if (spreading_factor < 7 || spreading_factor > 12)
    return "spreading factor " + std::to_string(spreading_factor) + " is outside 7..12";
  if (bandwidth_khz != 125 && bandwidth_khz != 250 && bandwidth_khz != 500)
    return "bandwidth " + std::to_string(bandwidth_khz) + " kHz is not 125, 250 or 500";
  if (coding_rate_denominator < 5 || coding_rate_denominator > 8)
    return "coding rate 4/" + std::to_string(coding_rate_denominator) + " is not 4/5..4/8";
  if (preamble_symbols < 6 || preamble_symbols > 65535)
    return "preamble length " + std::to_string(preamble_symbols) + " is outside 6..65535";
  if (frequency_hz < 902'000'000u || frequency_hz > 928'000'000u)
    return "frequency " + std::to_string(frequency_hz) + " Hz is outside 902..928 MHz (US915)";
  if (tx_power_dbm < 2 || tx_power_dbm > 20)
    return "power " + std::to_string(tx_power_dbm) + " dBm is outside 2..20";
  return {};
}

double symbol_time_ms(const LoraParams& params) {
  return std::ldexp(1.0, params.spreading_factor) / static_cast<double>(params.bandwidth_khz);
}

bool low_data_rate_optimize(const LoraParams& params) {
  return symbol_time_ms(params) >= 16.0;
}

int payload_symbols(const LoraParams& params, std::size_t payload_bytes) {
  const int sf = params.spreading_factor;
  const int de = low_data_rate_optimize(params) ? 1 : 0;
  const int ih = params.explicit_header ? 0 : 1;
  const int crc = params.crc_on ? 1 : 0;
  const int numerator = 8 * static_cast<int>(payload_bytes) - 4 * sf + 28 + 16 * crc - 20 * ih;
  const int denominator = 4 * (sf - 2 * de);
  // Integer ceiling of numerator / denominator for positive numerators.
  const int blocks = numerator > 0 ? (numerator + denominator - 1) / denominator : 0;
  return 8 + blocks * params.coding_rate_denominator;
}

double airtime_ms(const LoraParams& params, std::size_t payload_bytes) {
  const double t_sym = symbol_time_ms(params);
  const double preamble_ms = (params.preamble_symbols + 4.25) * t_sym;
  return preamble_ms + payload_symbols(params, payload_bytes) * t_sym;
}

std::size_t max_payload_under_dwell(const LoraParams& params, double dwell_limit_ms) {
  std::size_t best = 0;
  bool any = false;
  for (std::size_t n = 0; n <= 255; ++n) {
    if (airtime_ms(params, n) < dwell_limit_ms) {
      best = n;
      any = true;
    }
  }
  return any ? best : 0;
}

}  // namespace rb5::radio
