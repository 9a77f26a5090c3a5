// The air between emulated RN2903s: each frame reaches the other nodes after its time on air
// plus a latency, unless lost (seeded Bernoulli loss, or below the demodulator's SNR limit), with
// an RSSI from a log-distance path-loss model and an SNR against the thermal noise floor. Pure.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "radio/rn2903_emulator.hpp"

namespace rb5::radio {

struct ChannelConfig {
  double loss_probability = 0.0;    ///< each frame, each receiver, independently
  double latency_ms = 0.0;          ///< added after the time on air (processing, propagation)
  double distance_m = 200.0;        ///< between robot and base station
  double path_loss_exponent = 2.7;  ///< 2 free space, 2.7-3.5 indoors and tunnels
  double shadowing_sigma_db = 2.0;  ///< log-normal shadowing
  double noise_figure_db = 6.0;     ///< SX1276 receiver
  double antenna_gains_db = 0.0;    ///< both antennas together
  std::uint32_t seed = 1;
};

/// SNR below which the SX1276 cannot demodulate a spreading factor (datasheet table 13).
double demodulation_floor_snr_db(int spreading_factor);
/// Thermal noise in the bandwidth: -174 dBm/Hz + 10 log10(BW) + noise figure.
double noise_floor_dbm(int bandwidth_khz, double noise_figure_db);

struct Delivery {
  int to_node = 0;
  AirFrame frame;
  double arrival_ms = 0.0;
  double rssi_dbm = 0.0;
  double snr_db = 0.0;
};

struct ChannelStats {
  int frames_sent = 0;
  int frames_lost = 0;       ///< random loss
  int frames_too_weak = 0;   ///< under the demodulation floor
  int frames_delivered = 0;  ///< handed to a receiver (which may not be listening)
};

class SimulatedChannel {
 public:
  SimulatedChannel(ChannelConfig config, int node_count);
  /// A frame that node `from_node` starts sending; scheduled for every other node.
  void transmit(int from_node, const AirFrame& frame);
  /// Deliveries whose arrival time has come, in arrival order.
  std::vector<Delivery> due(double now_ms);
  /// Earliest pending arrival, or +inf.
  double next_arrival_ms() const;
  void set_loss_probability(double p) { config_.loss_probability = p; }
  void set_distance_m(double d) { config_.distance_m = d; }
  const ChannelConfig& config() const { return config_; }
  const ChannelStats& stats() const { return stats_; }

 private:
  double uniform();
  double gaussian();
  ChannelConfig config_;
  int node_count_;
  std::mt19937 rng_;
  std::vector<Delivery> pending_;
  ChannelStats stats_;
};

}  // namespace rb5::radio
