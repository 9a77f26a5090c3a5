// When a LoRa frame may go out: each frame under the US915 400 ms dwell limit, the transmitter
// under a configurable duty cycle (after a frame of T ms, wait T (1/d - 1) ms: the off-time rule
// LoRaWAN stacks use), and the drive-command rate derived from the drive frame's time on air.
#pragma once

#include <cstddef>

#include "radio/airtime.hpp"

namespace rb5::radio {

struct TxPolicy {
  double duty_cycle = 1.0;  ///< 0 < d <= 1 (US915 has no duty limit, only dwell)
  double dwell_limit_ms = kUs915DwellLimitMs;
  double drive_channel_share = 0.2;  ///< share of air time drive commands may take
  double turnaround_ms = 30.0;       ///< serial commands + rx re-arm around each frame
};

struct LinkTiming {
  double drive_interval_s = 0.2;  ///< time between drive commands
  double ack_timeout_s = 0.3;     ///< wait this long for an ack before retrying
};

/// Drive interval = drive frame airtime / min(share, duty): about 206 ms (4.9 Hz) at SF7/125.
double drive_interval_ms(const LoraParams& params, const TxPolicy& policy);
/// Longest command frame + ack + two turnarounds, with 50 % margin.
double ack_timeout_ms(const LoraParams& params, const TxPolicy& policy);
LinkTiming lora_link_timing(const LoraParams& params, const TxPolicy& policy);

/// The LoRa settings and policy a link sends under (absent for Wi-Fi).
struct LoraAirtime {
  LoraParams params;
  TxPolicy policy;
};

class TxScheduler {
 public:
  TxScheduler(LoraParams params, TxPolicy policy) : params_(params), policy_(policy) {}
  explicit TxScheduler(const LoraAirtime& lora) : TxScheduler(lora.params, lora.policy) {}
  /// Throws std::invalid_argument naming the frame when a frame of `frame_bytes` cannot stay
  /// under the dwell limit with these settings (e.g. any frame at SF11 or SF12 / 125 kHz).
  void require_fits_dwell(std::size_t frame_bytes, const char* what) const;
  /// Whether a frame of this size stays under the dwell limit at all.
  bool fits_dwell(std::size_t frame_bytes) const;
  /// Whether the duty cycle allows starting a frame now (and it fits the dwell limit), and the
  /// peer's turn (below) is over.
  bool can_send(double now_ms, std::size_t frame_bytes) const;
  /// Records a frame that started at now_ms. Half duplex: a peer that answers it (an ack, a join
  /// frame) is deaf to anything this end sends meanwhile, and so is this end to the answer. So
  /// with `answer_bytes` > 0 no frame starts until the answer had time to come: this frame's
  /// time on air, a turnaround, the answer's time on air and a turnaround; or until heard().
  void record(double now_ms, std::size_t frame_bytes, std::size_t answer_bytes = 0);
  /// A frame arrived: the peer's turn is over, this end may send.
  void heard() { answer_until_ms_ = -1e300; }
  double next_allowed_ms() const { return next_allowed_ms_; }
  /// Until when this end leaves the channel to the peer's answer (-1e300: not waiting).
  double answer_until_ms() const { return answer_until_ms_; }
  double airtime_used_ms() const { return airtime_used_ms_; }

 private:
  LoraParams params_;
  TxPolicy policy_;
  double next_allowed_ms_ = -1e300;
  double answer_until_ms_ = -1e300;
  double airtime_used_ms_ = 0.0;
};

}  // namespace rb5::radio
