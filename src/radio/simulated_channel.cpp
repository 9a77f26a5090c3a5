#include "radio/simulated_channel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace rb5::radio {

double demodulation_floor_snr_db(int spreading_factor) {
  // SF7 -7.5 dB ... SF12 -20 dB, 2.5 dB per step.
  return -7.5 - 2.5 * (spreading_factor - 7);
}

double noise_floor_dbm(int bandwidth_khz, double noise_figure_db) {
  return -174.0 + 10.0 * std::log10(bandwidth_khz * 1e3) + noise_figure_db;
}

SimulatedChannel::SimulatedChannel(ChannelConfig config, int node_count)
    : config_(config), node_count_(node_count), rng_(config.seed) {}

double SimulatedChannel::uniform() {
  // Own mapping from mt19937 (fully specified) so results are the same on every library.
  return static_cast<double>(rng_()) / 4294967296.0;
}

double SimulatedChannel::gaussian() {
  // Box-Muller on our own uniforms, for the same reason.
  const double u1 = std::max(uniform(), 1e-12), u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void SimulatedChannel::transmit(int from_node, const AirFrame& frame) {
  ++stats_.frames_sent;
  const double wavelength_m = 299'792'458.0 / static_cast<double>(frame.params.frequency_hz);
  const double pl_1m_db = 20.0 * std::log10(4.0 * std::numbers::pi / wavelength_m);
  const double d = std::max(config_.distance_m, 1.0);
  for (int node = 0; node < node_count_; ++node) {
    if (node == from_node) continue;
    const double shadowing_db = config_.shadowing_sigma_db * gaussian();
    const double lost_draw = uniform();
    const double path_loss_db =
        pl_1m_db + 10.0 * config_.path_loss_exponent * std::log10(d) + shadowing_db;
    const double rssi_dbm = frame.params.tx_power_dbm + config_.antenna_gains_db - path_loss_db;
    const double snr_db =
        rssi_dbm - noise_floor_dbm(frame.params.bandwidth_khz, config_.noise_figure_db);
    if (lost_draw < config_.loss_probability) {
      ++stats_.frames_lost;
      continue;
    }
    if (snr_db < demodulation_floor_snr_db(frame.params.spreading_factor)) {
      ++stats_.frames_too_weak;
      continue;
    }
    Delivery delivery;
    delivery.to_node = node;
    delivery.frame = frame;
    delivery.arrival_ms = frame.start_ms + frame.airtime_ms + config_.latency_ms;
    // The SX1276 reports SNR up to about +10 dB; the RN2903 prints integers.
    delivery.rssi_dbm = rssi_dbm;
    delivery.snr_db = std::min(snr_db, 10.0);
    pending_.push_back(std::move(delivery));
  }
}

std::vector<Delivery> SimulatedChannel::due(double now_ms) {
  std::vector<Delivery> ready;
  auto it = std::stable_partition(pending_.begin(), pending_.end(),
                                  [&](const Delivery& d) { return d.arrival_ms > now_ms; });
  ready.assign(std::make_move_iterator(it), std::make_move_iterator(pending_.end()));
  pending_.erase(it, pending_.end());
  std::stable_sort(ready.begin(), ready.end(), [](const Delivery& a, const Delivery& b) {
    return a.arrival_ms < b.arrival_ms;
  });
  stats_.frames_delivered += static_cast<int>(ready.size());
  return ready;
}

double SimulatedChannel::next_arrival_ms() const {
  double next = std::numeric_limits<double>::infinity();
  for (const auto& d : pending_) next = std::min(next, d.arrival_ms);
  return next;
}

}  // namespace rb5::radio
