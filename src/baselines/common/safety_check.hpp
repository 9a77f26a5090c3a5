// rb5's control-tick safety check for the baselines (the same rule as Explorer::control()):
// the footprint predicted under a command over the control config's safety horizon must keep
// `footprint_margin_m` from every obstacle seen (the last scan's points and the occupied cells
// of the grid within 2 m), or not get closer than it is now; turning in place keeps
// `turn_in_place_margin_m`, and turns and backing up also treat never-seen cells beside the
// robot as obstacles. An unsafe command is replaced by the nearest safe one (less turning,
// then slower, then turning in place) or by standing still.
#pragma once

#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "config/config.hpp"
#include "explorer/explored_grid.hpp"
#include "perception/scan.hpp"

namespace rb5::baselines {

struct SafetyResult {
  WheelCommand command;
  bool stopped = false;  ///< the wanted command was cut (changed)
};

class SafetyCheck {
 public:
  explicit SafetyCheck(const Config& config);

  /// Keeps the obstacle points of a new scan (base_link at `pose_map`) in the map frame.
  void set_scan(const Scan& scan, const Pose2& pose_map);
  /// A SLAM correction: the kept points follow it.
  void reanchor(const Pose2& correction);
  /// The safe command nearest to `wanted` at `pose_map`, given the grid's memory.
  SafetyResult filter(const WheelCommand& wanted, const Pose2& pose_map, const ExploredGrid& grid);

 private:
  double min_clearance(const WheelCommand& c, const Pose2& pose_map,
                       const std::vector<Vec2>& points) const;
  bool safe(const WheelCommand& c, const Pose2& pose_map, double now, double now_unknown) const;

  RobotConfig robot_;
  double margin_m_;
  double turn_margin_m_;
  double horizon_s_;
  bool unknown_blocks_sweep_;
  std::vector<Vec2> scan_map_;
  std::vector<Vec2> nearby_map_;
  std::vector<Vec2> unknown_map_;
};

/// Signed distance from a point (base_link) to the footprint rectangle: negative inside.
double footprint_distance(const Vec2& q_base, double half_length_m, double half_width_m);

}  // namespace rb5::baselines
