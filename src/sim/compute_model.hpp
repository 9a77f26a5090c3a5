// When the planning computer delivers (the paper's "hardware busy" case): planning steps are
// started at the planning rate; each takes a latency (the plan computed from a frame takes effect
// that long after the frame); a step that comes due while the previous one is still running, or
// while the computer is busy with something else (random busy periods), is skipped.
#pragma once

#include <cstdint>
#include <random>

namespace rb5::sim {

struct ComputeModelConfig {
  double planning_rate_hz = 2.0;   ///< nominal planning rate [Hz], 0.5-10
  double latency_mean_s = 0.05;    ///< frame-to-plan latency [s]
  double latency_jitter_s = 0.03;  ///< uniform +- around the mean [s]
  /// Chance per planning step that a busy period starts (communication, SLAM optimisation)
  /// during which no planning step starts; its duration is exponential with this mean [s].
  double busy_probability = 0.05;
  double busy_mean_s = 1.0;
};

class ComputeModel {
 public:
  ComputeModel(const ComputeModelConfig& config, std::uint64_t seed);

  /// Called at every planning tick time `t_s`: true when a planning step starts now (take a
  /// frame); then `ready_at_s()` is when its result takes effect.
  bool start_step(double t_s);
  /// Called when the started step's result has been applied.
  void finish_step() { running_ = false; }
  bool running() const { return running_; }
  double ready_at_s() const { return ready_at_s_; }
  double period_s() const { return 1.0 / config_.planning_rate_hz; }
  long skipped_steps() const { return skipped_; }
  long started_steps() const { return started_; }

 private:
  ComputeModelConfig config_;
  std::mt19937_64 rng_;
  bool running_ = false;
  double ready_at_s_ = 0.0;
  double busy_until_s_ = -1.0;
  long skipped_ = 0;
  long started_ = 0;
};

}  // namespace rb5::sim
