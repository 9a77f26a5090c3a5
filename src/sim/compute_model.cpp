#include "sim/compute_model.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rb5::sim {

ComputeModel::ComputeModel(const ComputeModelConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed) {
  if (!(config_.planning_rate_hz >= 0.5 && config_.planning_rate_hz <= 10.0)) {
    throw std::invalid_argument("planning rate " + std::to_string(config_.planning_rate_hz) +
                                " Hz is outside 0.5-10 Hz");
  }
  if (!(config_.latency_mean_s >= 0.0) || !(config_.latency_jitter_s >= 0.0) ||
      !(config_.busy_probability >= 0.0 && config_.busy_probability <= 1.0) ||
      !(config_.busy_mean_s >= 0.0)) {
    throw std::invalid_argument("compute model: latency, busy probability or duration invalid");
  }
}

bool ComputeModel::start_step(double t_s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (running_ || t_s < busy_until_s_) {
    ++skipped_;
    return false;
  }
  if (u(rng_) < config_.busy_probability) {
    std::exponential_distribution<double> busy(1.0 / std::max(1e-3, config_.busy_mean_s));
    busy_until_s_ = t_s + busy(rng_);
    ++skipped_;
    return false;
  }
  const double jitter = (2.0 * u(rng_) - 1.0) * config_.latency_jitter_s;
  ready_at_s_ = t_s + std::max(0.0, config_.latency_mean_s + jitter);
  running_ = true;
  ++started_;
  return true;
}

}  // namespace rb5::sim
