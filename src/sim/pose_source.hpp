// The pose the explorer gets: perfect (the true pose), or SLAM-like as RTAB-Map behaves: the
// map-frame estimate integrates the true motion with odometry-like errors (a random walk in x, y
// and yaw growing with the distance travelled, plus a small yaw bias), and occasional loop
// closures, when the robot revisits a place it saw long ago, pull the estimate back toward the
// truth in one jump. Metrics and collisions always use the true pose.
#pragma once

#include <cstdint>
#include <random>
#include <unordered_map>

#include "common/geometry.hpp"

namespace rb5::sim {

enum class PoseMode { kPerfect, kSlam };

struct SlamDriftConfig {
  double position_sigma_per_sqrt_m = 0.01;  ///< x, y random walk [m per sqrt(m travelled)]
  double yaw_sigma_per_sqrt_m = 0.004;      ///< yaw random walk [rad per sqrt(m travelled)]
  double yaw_sigma_per_sqrt_rad = 0.004;    ///< yaw random walk from turning [rad per sqrt(rad)]
  double yaw_bias_per_m = 0.0005;           ///< systematic yaw drift [rad per m travelled]
  /// Loop closure: a place (cell of this size) first visited at least `revisit_after_m` of travel
  /// ago is recognised with this probability per check, once at least `min_between_m` has passed
  /// since the last closure; the error then shrinks by `correction_fraction` at once.
  double place_cell_m = 2.0;
  double revisit_after_m = 15.0;
  double closure_probability = 0.5;
  double min_between_m = 5.0;
  double correction_fraction = 0.85;
  /// Random closures anywhere (visual re-localisation) [per metre travelled].
  double random_closure_per_m = 0.01;
};

class PoseSource {
 public:
  PoseSource(PoseMode mode, const SlamDriftConfig& config, const Pose2& start_map,
             std::uint64_t seed);

  /// Advances with the new true pose; returns the estimate (map frame).
  const Pose2& update(const Pose2& true_map);

  const Pose2& estimate_map() const { return estimate_map_; }
  /// True when the last update() was a loop-closure jump.
  bool jumped() const { return jumped_; }
  int loop_closures() const { return loop_closures_; }
  double travelled_m() const { return travelled_m_; }
  /// Current error |estimate - truth| [m].
  double position_error_m() const { return position_error_m_; }
  PoseMode mode() const { return mode_; }

 private:
  PoseMode mode_;
  SlamDriftConfig config_;
  Pose2 last_true_map_;
  Pose2 estimate_map_;
  std::mt19937_64 rng_;
  double travelled_m_ = 0.0;
  double last_closure_at_m_ = 0.0;
  int loop_closures_ = 0;
  bool jumped_ = false;
  double position_error_m_ = 0.0;
  std::unordered_map<std::int64_t, double>
      first_visit_m_;  ///< place key -> odometer at first visit
};

}  // namespace rb5::sim
