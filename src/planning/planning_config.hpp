// Parameters of the candidate generation and the Eq. 10 cost (paper Algorithm 1, Lines 5-8).
#pragma once

#include <cstddef>

namespace rb5 {

struct PlanningConfig {
  /// Clearance kept on each side beyond the robot's half width [m]: a candidate is feasible when
  /// its curve, swept by half width + this, stays in the local free space.
  double safety_margin_m = 0.10;
  /// End points spread evenly in bearing over the field of view (odd: one is straight ahead).
  std::size_t candidate_count = 31;
  /// Also end candidates in the middle of every gap between consecutive obstacles.
  bool gap_candidates = true;
  /// End points closer than this to the robot are not offered [m, from the camera ground point].
  double min_end_range_m = 0.8;
  /// End points farther than this are pulled in [m]; the scan's range limit caps it too.
  double max_end_range_m = 3.0;
  /// When the curve to a bearing's farthest end point is infeasible, up to this many end points
  /// in all are tried on that bearing, each `end_range_step_m` nearer (not under
  /// min_end_range_m); the first feasible one is kept.
  std::size_t end_range_attempts = 4;
  double end_range_step_m = 0.4;
  /// The cubic's free degree of freedom (Eq. 9): the slope at the end point, as a fraction of the
  /// end point's own direction: end slope = ratio * y_end / x_end in the robot frame. 1 arrives
  /// along the ray from the robot through the end point (radially outward: the free direction
  /// beyond a gap in a camera's view), 0 arrives parallel to the robot's heading.
  double end_slope_ratio = 1.0;
  /// Step between the points at which a curve is checked [m along x of the robot frame].
  double sample_step_m = 0.05;
  /// Camera ground range under which the ground is not visible to the D435 (about 0.5-0.9 m for
  /// the default mount): curve points closer than this need only clear the obstacle points, not be
  /// inside the observed field of view [m].
  double near_field_m = 0.9;
  /// Beyond near_field_m, the part of the swept disk that must lie inside the observed field of
  /// view grows linearly from the centre line alone to the whole disk at this range [m]: the
  /// ground beside the robot, just outside the current wedge, was in view a moment ago.
  double full_view_check_m = 2.0;
  /// Candidates whose curvature exceeds this anywhere are infeasible (tracking limit) [1/m].
  double max_curvature_per_m = 1.5;
  /// |y_end| under this makes the chosen candidate the straight line along the heading [m].
  double straight_tolerance_m = 0.05;
};

}  // namespace rb5
