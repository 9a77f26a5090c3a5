// Parameters of stage 1, perception (paper Algorithm 1, Line 3; SPEC "The exploration loop" 1).
// Field names are the YAML keys under `perception:` (snake_case, unit suffix). The height band
// is not duplicated here: its bottom is RobotConfig::clearance_m (obstacles lower than that are
// driven over) and its top is RobotConfig::height_m + height_margin_m.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/geometry.hpp"

namespace rb5 {

struct PerceptionConfig {
  /// Points farther than this horizontal distance from the camera's ground position are
  /// ignored; also the radius of the field-of-view vertices V_t [m]. SPEC: 3 m (D435 ideal range).
  double range_limit_m = 3.0;
  /// Band top above RobotConfig::height_m: points higher than height_m + this are overhead and
  /// ignored [m]. SPEC: 1.2 m robot + 0.1 m = 1.3 m.
  double height_margin_m = 0.1;
  /// epsilon: consecutive (in bearing) ground-projected points closer than this belong to one
  /// obstacle [m]. SPEC: 0.15 m.
  double cluster_epsilon_m = 0.15;
  /// Width of one bearing bin [rad]. Scan::points keeps the nearest in-band point per bin (so
  /// they come out ordered by bearing without a sort) and FreeSpaceProfile has one entry per bin.
  /// 0.25 deg is about 1.7 D435 pixel columns at the image centre.
  double bearing_resolution_rad = deg_to_rad(0.25);
  /// Scan::nearest_ahead_m looks in the corridor |y_base| <= RobotConfig::half_width_m() + this
  /// straight ahead of the robot [m].
  double corridor_margin_m = 0.05;
  /// Negative obstacles: a valid return this far below the ground plane means the floor is not
  /// where it should be (a drop, stairs down, a hole) [m]. Larger than floor noise: the D435's 2 %
  /// depth error plus a few degrees of body roll/pitch on rough ground.
  double negative_obstacle_depth_m = 0.15;
  /// A bearing bin reports a negative obstacle only with at least this many such returns
  /// [points], so that single noisy pixels do not stop the robot.
  int negative_obstacle_min_points = 20;

  /// Throws std::invalid_argument naming the first field out of range.
  void validate() const {
    auto require = [](bool ok, const char* field, double value, const char* rule) {
      if (!ok) {
        throw std::invalid_argument(std::string("perception.") + field + " = " +
                                    std::to_string(value) + " is invalid: " + rule);
      }
    };
    require(std::isfinite(range_limit_m) && range_limit_m > 0.0 && range_limit_m <= 100.0,
            "range_limit_m", range_limit_m, "must be in (0, 100]");
    require(std::isfinite(height_margin_m) && height_margin_m >= 0.0 && height_margin_m <= 10.0,
            "height_margin_m", height_margin_m, "must be in [0, 10]");
    require(
        std::isfinite(cluster_epsilon_m) && cluster_epsilon_m > 0.0 && cluster_epsilon_m <= 10.0,
        "cluster_epsilon_m", cluster_epsilon_m, "must be in (0, 10]");
    require(std::isfinite(bearing_resolution_rad) && bearing_resolution_rad >= deg_to_rad(0.01) &&
                bearing_resolution_rad <= deg_to_rad(10.0),
            "bearing_resolution_rad", bearing_resolution_rad,
            "must be in [0.01 deg, 10 deg] (in radians)");
    require(
        std::isfinite(corridor_margin_m) && corridor_margin_m >= 0.0 && corridor_margin_m <= 10.0,
        "corridor_margin_m", corridor_margin_m, "must be in [0, 10]");
    require(std::isfinite(negative_obstacle_depth_m) && negative_obstacle_depth_m > 0.0 &&
                negative_obstacle_depth_m <= 10.0,
            "negative_obstacle_depth_m", negative_obstacle_depth_m, "must be in (0, 10]");
    require(negative_obstacle_min_points >= 1 && negative_obstacle_min_points <= 1000000,
            "negative_obstacle_min_points", negative_obstacle_min_points,
            "must be in [1, 1000000]");
  }
};

}  // namespace rb5
