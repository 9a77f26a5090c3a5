// The output of one planning step (paper Algorithm 1, Lines 5-8): every candidate with its
// feasibility (for visualisation) and the chosen path function phi_t.
#pragma once

#include <cstddef>
#include <vector>

#include "path/path_function.hpp"

namespace rb5 {

/// Why a candidate was rejected (kNone = feasible).
enum class Infeasibility {
  kNone,
  kTooShort,     ///< end point closer than min_end_range_m
  kBehind,       ///< end point not ahead of the robot (x_end <= 0 in the robot frame)
  kTooCurved,    ///< curvature above max_curvature_per_m
  kObstacle,     ///< the swept curve comes closer than half width + margin to an obstacle point
  kOutsideView,  ///< the swept curve leaves the field of view
  kUnobserved,   ///< the swept curve crosses a blind (unobserved) bearing bin
};

const char* to_string(Infeasibility why);

struct Candidate {
  Vec2 end_base = Vec2::Zero();  ///< end point in base_link at the planning time [m]
  double bearing_rad = 0.0;      ///< atan2 of end_base, seen from the robot centre [rad]
  CubicPath path;                ///< Eq. 9 cubic, anchored at the robot's map pose
  bool from_gap = false;         ///< ends in the middle of a gap between two obstacles
  /// Ends on a frontier of the local free space: the far edge of the view (nothing seen in its
  /// direction within the range) or a gap between obstacles. Candidates that end short of an
  /// obstacle are only used when no feasible candidate reaches a frontier.
  bool reaches_frontier = false;
  Infeasibility infeasible = Infeasibility::kNone;
  bool feasible() const { return infeasible == Infeasibility::kNone; }
};

struct PlanResult {
  std::vector<Candidate> candidates;  ///< ordered by bearing, right (negative) to left
  bool stuck = true;                  ///< no feasible candidate (Algorithm 1, Line 6)
  bool straight = false;              ///< the chosen phi is the line along the heading
  bool fallback = false;  ///< no feasible candidate reaches a frontier: chosen among short ones
  std::size_t chosen_index = 0;  ///< into candidates (valid unless stuck)
  /// The largest contiguous run [begin, end) of feasible frontier-reaching candidates (or, with
  /// `fallback`, of feasible ones).
  std::size_t run_begin = 0;
  std::size_t run_end = 0;
  PathFunction phi;                  ///< the chosen phi_t in the map frame (valid unless stuck)
  double max_curvature_per_m = 0.0;  ///< of the chosen phi over its defined span [1/m]
};

}  // namespace rb5
