#include "radio/tx_scheduler.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "radio/frame.hpp"

namespace rb5::radio {

double drive_interval_ms(const LoraParams& params, const TxPolicy& policy) {
  const double airtime = airtime_ms(params, frame_size(MessageType::drive));
  const double share = std::min(policy.drive_channel_share, policy.duty_cycle);
  return airtime / std::max(share, 1e-6);
}

double ack_timeout_ms(const LoraParams& params, const TxPolicy& policy) {
  std::size_t longest_command = 0;
  for (auto type : {MessageType::mode, MessageType::position, MessageType::hand_back,
                    MessageType::estop_release, MessageType::help_request})
    longest_command = std::max(longest_command, frame_size(type));
  const double round_trip = airtime_ms(params, longest_command) +
                            airtime_ms(params, frame_size(MessageType::ack)) +
                            2.0 * policy.turnaround_ms;
  return 1.5 * round_trip;
}

LinkTiming lora_link_timing(const LoraParams& params, const TxPolicy& policy) {
  return {drive_interval_ms(params, policy) / 1000.0, ack_timeout_ms(params, policy) / 1000.0};
}

void TxScheduler::require_fits_dwell(std::size_t frame_bytes, const char* what) const {
  if (fits_dwell(frame_bytes)) return;
  throw std::invalid_argument(
      std::string("a ") + what + " frame (" + std::to_string(frame_bytes) + " bytes) takes " +
      std::to_string(airtime_ms(params_, frame_bytes)) + " ms on air at SF" +
      std::to_string(params_.spreading_factor) + "/" + std::to_string(params_.bandwidth_khz) +
      " kHz, over the dwell limit of " + std::to_string(policy_.dwell_limit_ms) +
      " ms: use a lower spreading factor or a wider bandwidth");
}

bool TxScheduler::fits_dwell(std::size_t frame_bytes) const {
  return airtime_ms(params_, frame_bytes) < policy_.dwell_limit_ms;
}

bool TxScheduler::can_send(double now_ms, std::size_t frame_bytes) const {
  return fits_dwell(frame_bytes) && now_ms >= next_allowed_ms_ && now_ms >= answer_until_ms_;
}

void TxScheduler::record(double now_ms, std::size_t frame_bytes, std::size_t answer_bytes) {
  const double airtime = airtime_ms(params_, frame_bytes);
  airtime_used_ms_ += airtime;
  next_allowed_ms_ = now_ms + airtime / std::max(policy_.duty_cycle, 1e-6);
  answer_until_ms_ = answer_bytes == 0 ? -1e300
                                       : now_ms + airtime + 2.0 * policy_.turnaround_ms +
                                             airtime_ms(params_, answer_bytes);
}

}  // namespace rb5::radio
