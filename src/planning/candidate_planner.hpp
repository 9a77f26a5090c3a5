// Candidate path functions and the cost of Eq. 10 (paper Algorithm 1, Lines 5-8).
//
// From one Scan (base_link at the frame's time) and the robot's map pose: cubic candidates (Eq. 9)
// from the robot to end points on the edge of the local free space Q^V_t (the far edge of the
// view in `candidate_count` evenly spread bearings, and the middle of every gap between
// consecutive obstacles); feasible = the curve swept by half width + safety margin stays in the
// free space (inside the observed field of view, clear of every obstacle point); Eq. 10 = the
// middle candidate of the largest contiguous feasible run in bearing order. Allocation-free after
// the first call with a given scan size. A candidate that ends short of an obstacle (not on a
// frontier) only counts when no feasible candidate reaches a frontier, so that the robot heads
// through gaps and along open directions rather than up to the nearest obstacle.
#pragma once

#include <span>
#include <vector>

#include "common/robot_config.hpp"
#include "perception/scan.hpp"
#include "planning/plan_result.hpp"
#include "planning/planning_config.hpp"

namespace rb5 {

/// Checks a planning configuration; throws std::invalid_argument naming the bad field.
void validate(const PlanningConfig& config);

class CandidatePlanner {
 public:
  /// Throws std::invalid_argument on a bad configuration.
  CandidatePlanner(const RobotConfig& robot, const PlanningConfig& config);

  /// One planning step. `scan` is in base_link at `pose_map` (the robot's map pose at the frame's
  /// time); throws std::invalid_argument on a non-finite pose. The result stays valid until the
  /// next call.
  /// `memory_points_base`: obstacles remembered from earlier frames (e.g. the occupied cells of
  /// the explored region near the robot, in base_link now) that a feasible curve must clear too:
  /// an obstacle that has left the field of view beside the robot is still there.
  const PlanResult& update(const Scan& scan, const Pose2& pose_map,
                           std::span<const Vec2> memory_points_base = {});

  const PlanResult& result() const { return result_; }
  const PlanningConfig& config() const { return config_; }
  /// Half width + safety margin: the clearance a feasible curve keeps from obstacle points [m].
  double clearance_m() const { return clearance_m_; }

 private:
  void add_candidate(const Scan& scan, const Pose2& pose_map, const Vec2& end_base, bool from_gap,
                     bool reaches_frontier);
  Infeasibility check(const Scan& scan, const CubicPath& local_path) const;
  std::span<const Vec2> memory_;

  RobotConfig robot_;
  PlanningConfig config_;
  double clearance_m_ = 0.0;
  PlanResult result_;
  std::vector<int> unobserved_prefix_;  ///< unobserved bins in [0, k), per profile bin
  /// The scan's points and the memory points of this update, sorted by x: check() tests a sample
  /// only against the points within clearance_m_ of it in x (a window that slides forward with
  /// the samples), not against all of them. The same test on the same numbers: a point farther
  /// than the clearance in x cannot be nearer than it.
  std::vector<Vec2> obstacles_by_x_;
};

}  // namespace rb5
