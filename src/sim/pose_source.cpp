#include "sim/pose_source.hpp"

#include <cmath>

namespace rb5::sim {

PoseSource::PoseSource(PoseMode mode, const SlamDriftConfig& config, const Pose2& start_map,
                       std::uint64_t seed)
    : mode_(mode),
      config_(config),
      last_true_map_(start_map),
      estimate_map_(start_map),
      rng_(seed) {}

const Pose2& PoseSource::update(const Pose2& true_map) {
  jumped_ = false;
  const Pose2 delta = last_true_map_.inverse().compose(true_map);  // motion in the old body frame
  const double ds = delta.position().norm();
  const double dyaw = std::abs(delta.yaw_rad);
  last_true_map_ = true_map;
  travelled_m_ += ds;
  if (mode_ == PoseMode::kPerfect) {
    estimate_map_ = true_map;
    return estimate_map_;
  }
  std::normal_distribution<double> n01(0.0, 1.0);
  Pose2 noisy = delta;
  if (ds > 0.0 || dyaw > 0.0) {
    const double sp = config_.position_sigma_per_sqrt_m * std::sqrt(ds);
    noisy.x_m += sp * n01(rng_);
    noisy.y_m += sp * n01(rng_);
    noisy.yaw_rad += config_.yaw_sigma_per_sqrt_m * std::sqrt(ds) * n01(rng_) +
                     config_.yaw_sigma_per_sqrt_rad * std::sqrt(dyaw) * n01(rng_) +
                     config_.yaw_bias_per_m * ds;
  }
  estimate_map_ = estimate_map_.compose(noisy);

  // Loop closure on revisiting a place seen long ago (or, rarely, anywhere).
  const auto key_of = [this](const Pose2& p) {
    const auto cx = static_cast<std::int64_t>(std::floor(p.x_m / config_.place_cell_m));
    const auto cy = static_cast<std::int64_t>(std::floor(p.y_m / config_.place_cell_m));
    return cx * 1000003 + cy;
  };
  const std::int64_t key = key_of(true_map);
  auto [it, inserted] = first_visit_m_.try_emplace(key, travelled_m_);
  bool closure = false;
  if (ds > 0.0 && travelled_m_ - last_closure_at_m_ >= config_.min_between_m) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const bool revisit = !inserted && travelled_m_ - it->second >= config_.revisit_after_m;
    // One check per place entered: probability spread over the steps inside a place cell.
    if (revisit && u(rng_) < config_.closure_probability * ds / config_.place_cell_m)
      closure = true;
    if (u(rng_) < config_.random_closure_per_m * ds) closure = true;
  }
  if (closure) {
    // error = estimate relative to truth; keep (1 - fraction) of it.
    const Pose2 error = estimate_map_.compose(true_map.inverse());
    const double keep = 1.0 - config_.correction_fraction;
    const Pose2 reduced{error.x_m * keep, error.y_m * keep, error.yaw_rad * keep};
    estimate_map_ = reduced.compose(true_map);
    last_closure_at_m_ = travelled_m_;
    ++loop_closures_;
    jumped_ = true;
  }
  position_error_m_ = (estimate_map_.position() - true_map.position()).norm();
  return estimate_map_;
}

}  // namespace rb5::sim
