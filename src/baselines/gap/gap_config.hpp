// Parameters of the authors' reactive gap follower (their published ROS packages; ../SPEC.md).
#pragma once

namespace rb5::baselines {

struct GapConfig {
  double max_forward_m = 1.2;         ///< points farther ahead than this are dropped [m], (0, 10]
  double sentinel_lateral_m = 0.8;    ///< the two edge points' lateral offset [m], (0, 5]
  double sentinel_forward_m = 0.894;  ///< and their distance ahead [m], (0, 10]
  double warn_gap_m = 0.4;            ///< a gap narrower than this logs a warning [m], >= 0
  double k_e = 0.2;                   ///< Eq. 4 on the line to the gap's middle [1/m], > 0
  double straight_deg = 2.0;          ///< heading error under this: straight on [deg], (0, 90)
  double turn_only_deg = 10.0;        ///< above this: turn in place [deg], [straight_deg, 180)
  int turn_percent = 100;             ///< the bang-bang joystick values [%], (0, 100]
  int forward_percent = 100;
  /// The authors' robot has no recovery: when rb5's safety check has held it this long in
  /// front of a gap it cannot pass, it is stuck and asks for help [s], (0, 600].
  double blocked_to_stuck_s = 5.0;
};

/// Throws std::invalid_argument naming the bad field.
void validate(const GapConfig& config);

}  // namespace rb5::baselines
