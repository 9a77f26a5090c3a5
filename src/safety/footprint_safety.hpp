// The footprint safety filter: a wheel command -> the nearest safe command and its clearance,
// outside any controller (as nav2's collision checker or an OMPL state-validity checker).
//
// The robot's footprint rectangle, predicted under a command over `horizon_s`, must keep
// `margin_m` from every obstacle seen (the last scan's points, kept in the map frame, and the
// occupied cells of the explored grid within `memory_radius_m`) or not get closer than it is
// now. A grid cell is a square, not its centre, and the wall it stands for may reach into the
// free cell next to it (a free cell is free by its centre): a cell counts
// `memory_inflation_cells` cells nearer than its centre; a point under the footprint now (pose
// drift) counts by its depth, so a command may make it shallower, never deeper; whatever "not
// closer than now" allows, no command brings a point, or a cell's square (unless a trail footprint
// held it as deep), under the footprint. Turning in place
// keeps `turn_margin_m`. Turning and backing up sweep ground beside and behind the robot the camera
// does not see now: there, cells never seen and free cells from before the last SLAM correction
// count as obstacles too
// (`unknown_blocks_sweep`), except under the footprint itself; driving straight on is checked
// against seen obstacles only. An unsafe command is replaced by the nearest safe one (half, a
// quarter of the turn rate, none; then half the speed; then turning in place); a turn refused
// there is driven as an arc turning the wanted way about a point `arc_radius_m` to one side,
// forward first, then backward (a multi-point turn; each arc keeps the turn margin, as turning in
// place); else made room for: straight on or back, at `room_speed_mps`, towards the nearest pose
// within `room_max_m` from which the turn passes; else by standing still. Used by
// Explorer::control() and by the baselines.
//
// Units SI, poses are base_link in map. Buffers are reserved up front: no allocation per tick
// for scans up to a few thousand points.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "control/control_config.hpp"
#include "explorer/explored_grid.hpp"
#include "explorer/explorer_config.hpp"
#include "perception/scan.hpp"

namespace rb5 {

struct FootprintSafetyParams {
  double half_length_m = 0.4955;
  double half_width_m = 0.381;
  double margin_m = 0.05;       ///< control.footprint_margin_m
  double turn_margin_m = 0.15;  ///< max(margin_m, explorer.turn_in_place_margin_m)
  double horizon_s = 0.6;       ///< control.safety_horizon_s
  bool unknown_blocks_sweep = true;
  double memory_radius_m = 2.0;         ///< explorer.safety_memory_radius_m
  double memory_inflation_cells = 1.0;  ///< explorer.safety_memory_inflation_cells
  double scan_memory_m = 2.0;           ///< explorer.safety_scan_memory_m
  double room_max_m = 0.0;              ///< explorer.safety_room_max_m (0: no room-making)
  double room_speed_mps = 0.15;         ///< explorer.safety_room_speed_mps
  double arc_radius_m = 0.0;            ///< explorer.safety_arc_radius_m (0: no turning arcs)
};
FootprintSafetyParams footprint_safety_params(const RobotConfig& robot,
                                              const ControlConfig& control,
                                              const ExplorerConfig& explorer);

struct SafetyVerdict {
  WheelCommand command;  ///< the safe command (== wanted when that was safe)
  bool stopped = false;  ///< the wanted command was refused (changed)
  /// Of `command` over the horizon to seen obstacles [m]; +inf when not computed (standing
  /// still, or no obstacle); for a refused command with no substitute, the clearance now.
  double clearance_m = 0.0;
  /// The substitute drives straight on or back to where the wanted turn passes.
  bool making_room = false;
  /// The substitute is an arc, forward or back, turning the wanted way (a refused turn).
  bool arc = false;
};

class FootprintSafety {
 public:
  explicit FootprintSafety(const FootprintSafetyParams& params);

  /// Keeps the obstacle points of a new scan (base_link at `pose_map`) in the map frame, and
  /// those of the recent scans taken within `scan_memory_m` of the robot.
  void set_scan(const Scan& scan, const Pose2& pose_map);
  /// A SLAM correction (map_new <- map_old): the kept points and the trail follow it.
  void reanchor(const Pose2& correction);
  /// Collects the obstacles and the never-seen cells around `pose_map` from the kept scan points
  /// and `grid` (an empty grid: the scan points only), and adds `pose_map` to the trail of
  /// footprints. Call once per tick before the queries.
  void gather(const Pose2& pose_map, const ExploredGrid& grid);

  /// Free distance ahead of the front within the footprint's width plus `side_margin_m` [m].
  double obstacle_ahead_m(const Pose2& pose_map, double side_margin_m) const;
  /// Smallest signed footprint distance to `points` over the horizon under `command`.
  double clearance_m(const WheelCommand& command, const Pose2& pose_map) const;
  /// Whether `command` is safe at `pose_map` (after gather()).
  bool is_safe(const WheelCommand& command, const Pose2& pose_map) const;
  /// `wanted` if safe; else, with `substitute`, the nearest safe command, without it zero.
  SafetyVerdict filter(const WheelCommand& wanted, const Pose2& pose_map, bool substitute) const;

  const std::vector<Vec2>& scan_points_map() const { return scan_map_; }
  const std::vector<Vec2>& obstacles_map() const { return nearby_map_; }
  const std::vector<Vec2>& unknown_map() const { return unknown_map_; }
  const FootprintSafetyParams& params() const { return params_; }

 private:
  /// Pose2::to_child with the pose's cos and sin computed once for many points (the same values,
  /// the same arithmetic: bit for bit the same result; sincos per point was a sixth of a run).
  struct ChildFrame {
    ChildFrame() = default;
    explicit ChildFrame(const Pose2& pose)
        : x_m(pose.x_m), y_m(pose.y_m), c(std::cos(pose.yaw_rad)), s(std::sin(pose.yaw_rad)) {}
    Vec2 operator()(const Vec2& point_parent) const {
      const double dx = point_parent.x() - x_m, dy = point_parent.y() - y_m;
      return {c * dx + s * dy, -s * dx + c * dy};
    }
    double x_m = 0.0, y_m = 0.0, c = 1.0, s = 0.0;
  };
  static constexpr int kHorizonPoses = 7;  // footprint poses checked along the horizon (0: now)
  /// One command's sweep over a point set: the smallest distance over the horizon of all
  /// points; of the points outside the footprint now, per side of the robot (left, right), the
  /// distance now and the smallest over the horizon;
  /// whether a point under the footprint now gets deeper.
  struct Sweep {
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    double min_m = kInf;
    std::array<double, 2> now_m{kInf, kInf};
    std::array<double, 2> worst_m{kInf, kInf};
    bool deeper = false;
  };
  void predict(const WheelCommand& c, const Pose2& pose_map,
               std::array<Pose2, kHorizonPoses>& poses) const;
  Sweep sweep(const WheelCommand& c, const Pose2& pose_map, const std::vector<Vec2>& points,
              std::size_t inflated_from = SIZE_MAX, double inflation_m = 0.0,
              double square_m = 0.0) const;
  static bool passes(const Sweep& s, double margin_m);
  double obstacle_clearance(const WheelCommand& c, const Pose2& pose_map) const;
  bool safe(const WheelCommand& c, const Pose2& pose_map, double& clearance_m,
            bool as_turn = false) const;
  bool turning_arc(double turn_radps, const Pose2& pose_map, SafetyVerdict& v) const;
  bool room_to_turn(double turn_radps, const Pose2& pose_map, SafetyVerdict& v) const;

  /// What a grid cell index depends on (a kept scan's cached cells stay valid while it holds).
  struct GridGeometry {
    Vec2 origin_map = Vec2::Zero();
    double cell_m = 0.0;
    int width = 0, height = 0;
    bool operator==(const GridGeometry&) const = default;
  };
  /// One kept scan: where it was taken and its obstacle points (map frame), and each point's
  /// grid cell (ExploredGrid::index_of's, {-1, -1} outside the grid), valid while the grid's
  /// geometry is `cells_for` and the points are unchanged (`cells_valid`).
  struct KeptScan {
    Pose2 pose_map;
    std::vector<Vec2> points_map;
    std::vector<GridIndex> cells;
    GridGeometry cells_for;
    bool cells_valid = false;
    bool used = false;
  };
  static constexpr std::size_t kKeptScans = 24;
  static constexpr std::size_t kTrailPoses = 48;
  void gather_memory(const Pose2& pose_map, const ExploredGrid& grid, const GridIndex& centre,
                     int radius_cells);
  void gather_unknown(const Pose2& pose_map, const ExploredGrid& grid, const GridIndex& centre);
  bool on_trail(const Vec2& p_map) const;
  /// The nearest a trail footprint came to `p_map` (signed, as footprint_distance) [m].
  double trail_m(const Vec2& p_map) const;

  FootprintSafetyParams params_;
  std::vector<Vec2> scan_map_;
  std::array<KeptScan, kKeptScans> kept_;
  std::size_t newest_kept_ = 0;
  // Footprints the robot stood on lately (map frame): known free, whatever the grid's epoch.
  std::array<Pose2, kTrailPoses> trail_;
  std::size_t trail_size_ = 0, trail_next_ = 0;
  // Per cell of the memory window: the index (+1) into nearby_map_ of the kept point standing
  // for an occupied cell, 0 for none.
  std::vector<std::uint32_t> window_point_;
  // Per cell of the memory window: that point's footprint distance, NaN until first needed.
  std::vector<double> window_distance_m_;
  // The trail's poses as child frames (cos and sin once per gather, not per cell checked).
  std::array<ChildFrame, kTrailPoses> trail_frames_;
  std::vector<Vec2> nearby_map_;  // the scan points, then (from memory_from_) grid cells
  std::size_t memory_from_ = 0;
  double memory_inflation_m_ = 0.0;
  double memory_square_m_ = 0.0;  // a cell's square reaches this far from its centre
  std::vector<Vec2> unknown_map_;
};

/// Signed distance from a point (base_link) to the footprint rectangle: negative inside, by how
/// deep the point is.
double footprint_distance(const Vec2& q_base, double half_length_m, double half_width_m);

}  // namespace rb5
