// The authors' gap choice and joystick commands (their point-cloud wrapper and static planner,
// ../SPEC.md "The authors' reactive baseline"), as plain functions of a point set and an angle.
#pragma once

#include <vector>

#include "baselines/gap/gap_config.hpp"
#include "perception/scan.hpp"

namespace rb5::baselines {

/// A point in the authors' level camera frame: lateral x to the right, forward z [m].
struct GapPoint {
  double lateral_m = 0.0;
  double forward_m = 0.0;
};

struct Gap {
  GapPoint left_end;     ///< the end with the smaller lateral x
  GapPoint right_end;    ///< the end with the larger lateral x
  double width_m = 0.0;  ///< the difference in lateral x
  GapPoint middle;
  bool warning = false;  ///< narrower than warn_gap_m (the authors only log this)
};

/// The scan's obstacle points in the authors' frame (seen from the camera's ground position),
/// without those farther ahead than max_forward_m.
std::vector<GapPoint> gap_points(const Scan& scan, const GapConfig& config);

/// Adds the two sentinels, sorts by lateral x and returns the largest difference between
/// neighbours (the first one on a tie).
Gap find_gap(std::vector<GapPoint> points, const GapConfig& config);

/// A joystick command in percent (turn > 0 = left).
struct JoystickPercent {
  int turn = 0;
  int forward = 0;
  bool operator==(const JoystickPercent&) const = default;
};

/// Bang-bang: |error| < straight_deg -> (0, forward); up to turn_only_deg -> (+-turn, forward);
/// above -> (+-turn, 0). `heading_error_rad` > 0 = the target is to the left.
JoystickPercent bang_bang(double heading_error_rad, const GapConfig& config);

}  // namespace rb5::baselines
