// Time on air of a LoRa frame by Semtech's formula (SX1276 datasheet section 4.1.1.7, AN1200.13).
#pragma once

#include <cstddef>

#include "radio/lora_params.hpp"

namespace rb5::radio {

/// Symbol duration 2^SF / BW [ms].
double symbol_time_ms(const LoraParams& params);
/// Low data rate optimisation: the SX1276 requires it when a symbol lasts 16 ms or more
/// (SF11 and SF12 at 125 kHz); the RN2903 switches it on by itself in that case.
bool low_data_rate_optimize(const LoraParams& params);
/// Number of payload symbols (incl. the 8 fixed ones).
int payload_symbols(const LoraParams& params, std::size_t payload_bytes);
/// Preamble + header + payload time on air [ms].
double airtime_ms(const LoraParams& params, std::size_t payload_bytes);

/// US915 (FCC 15.247) limit on the time on air of one frame on one channel.
inline constexpr double kUs915DwellLimitMs = 400.0;

/// Largest payload that stays under `dwell_limit_ms` with these settings (0 if none fits).
std::size_t max_payload_under_dwell(const LoraParams& params,
                                    double dwell_limit_ms = kUs915DwellLimitMs);

}  // namespace rb5::radio
