// Gains and limits of the guiding vector field (Eq. 4) and of the tracking controller.
#pragma once

namespace rb5 {

struct ControlConfig {
  /// Eq. 4 convergence gain k_e [1/m^2 for a distance-like phi]: near-straight, normal and sharp.
  double k_e_straight = 0.05;
  double k_e_normal = 0.1;
  double k_e_sharp = 0.4;
  /// Curvature thresholds choosing k_e: max curvature below `straight` -> k_e_straight, above
  /// `sharp` -> k_e_sharp, in between -> k_e_normal [1/m].
  double curvature_straight_per_m = 0.05;
  double curvature_sharp_per_m = 0.5;
  /// Turn rate per radian of heading error (feedback part) [1/s].
  double heading_gain_per_s = 2.0;
  /// Add the feed-forward turn rate of the field's own rotation along the motion (Garcia de Marina
  /// et al. 2017, uses the Hessian of phi).
  bool feedforward = true;
  /// Line 14 step theta: varphi_t = normalize(varphi_{t-1} + theta * unit(Delta phi(p_t))).
  /// Large theta follows the field at once; small theta smooths it [-].
  double theta = 4.0;
  /// Cruise speed, capped by RobotConfig::max_speed_mps [m/s].
  double cruise_speed_mps = 0.5;
  /// Speed falls linearly to zero as |heading error| grows to this (turn in place beyond) [rad].
  double heading_stop_rad = 1.0;
  /// Obstacle proximity ahead (from the robot's front): stop under `stop`, full speed over `slow`.
  double stop_distance_m = 0.4;
  double slow_distance_m = 1.5;
  /// Distance between left and right wheel contact lines: skid steering shares the top wheel speed
  /// between forward motion and turning, |v| + |w| * track / 2 <= max speed [m].
  double track_width_m = 0.6;
  /// Safety check at every tick: the footprint, inflated by this, predicted over the horizon under
  /// the command, must clear every obstacle point of the last scan (and of the map nearby) [m, s].
  double footprint_margin_m = 0.05;
  double safety_horizon_s = 0.6;
};

}  // namespace rb5
