// Parameters of the explorer (paper Algorithm 1 as an object) beyond planning and control.
#pragma once

#include <vector>

#include "common/geometry.hpp"

namespace rb5 {

struct ExplorerConfig {
  /// The explored region P: a 2D grid in the map frame [m per cell, m per side, centred on the
  /// first pose unless a boundary is given, then on its bounding box].
  double grid_cell_m = 0.1;
  double grid_size_m = 200.0;
  /// The bounded space Q as a polygon V in the map frame (paper Problem 1), counter-clockwise or
  /// clockwise; empty = unbounded (exploration ends when no reachable frontier is left).
  std::vector<Vec2> boundary_map;
  /// Frontiers count up to this distance outside V [m]: V is fixed in the map frame while the
  /// SLAM map drifts until a loop closure, so ground seen just outside V may be inside it in
  /// truth (a drifted tunnel). Coverage is of V itself. 0.5 m from seed sweeps of the shipped
  /// worlds (docs/core.md); 0.75-1 m cost an extra help request there.
  double boundary_tolerance_m = 0.5;
  /// With a boundary: done when this fraction of its known-reachable area is explored [-].
  double done_coverage_fraction = 0.98;
  /// A frame is blind when fewer than this fraction of the profile's bins are observed; it never
  /// counts as free. After `blind_frames_to_stuck` blind frames in a row the robot asks for help.
  double min_observed_fraction = 0.2;
  int blind_frames_to_stuck = 10;
  /// Recovery before asking for help: turn in place up to `recovery_turn_rad` looking for a way,
  /// then back off `recovery_backoff_m`, then head for the nearest remembered frontier.
  double recovery_turn_rate_radps = 0.5;
  double recovery_turn_rad = 6.2832;
  double recovery_backoff_m = 0.4;
  double recovery_backoff_speed_mps = 0.15;
  /// Turning in place is allowed only while the swept footprint keeps this clearance from every
  /// known obstacle point (its corners sweep the ground beside the robot, outside the view) [m].
  double turn_in_place_margin_m = 0.15;
  /// Turning in place and backing up sweep ground beside and behind the robot that the camera
  /// does not see now: cells of P never seen (unknown) within the swept footprint count as
  /// obstacles for these motions (an unseen inner corner), except under the footprint itself.
  bool unknown_blocks_sweep = true;
  /// Ray clearing of P (see ExploredGrid::set_clearing): occupied cells seen through at a camera
  /// range of at least `clear_from_m`, `clear_short_m` short of the ray's end, become free (wall
  /// copies left by SLAM drift, noise returns). Under clear_from_m nothing is cleared: the
  /// default mount's view reaches 0.45 + 1.0 tan(16 deg) = 0.74 m high there, so an overhang
  /// higher than that seen from afar stays remembered only until a ray passes under it at
  /// 1.0-3 m; set clear_from_m beyond the range limit to never clear [m].
  double clear_from_m = 1.0;
  double clear_short_m = 0.25;
  /// Local view exhausted: less than `exhausted_min_gain_m2` of new area seen over the last
  /// `exhausted_window_s` -> head for the nearest remembered frontier.
  double exhausted_window_s = 6.0;
  double exhausted_min_gain_m2 = 0.5;
  /// Ask for help (Stuck) when the explored area has not grown by exhausted_min_gain_m2 for this
  /// long, whatever recovery and frontier travel are trying [s].
  double help_after_s = 90.0;
  /// With no frontier the planner's clearance reaches, the robot asks for help at the nearest
  /// frontier its body (half width + this) reaches over seen free cells (a gap narrower than the
  /// planner accepts), else at the nearest one in a straight line. Negative by default: P shows
  /// a gap narrower than it is (a cell is occupied by any point in it, and SLAM drift doubles
  /// walls: the 0.90 m tunnel entrance shows as 0.6-0.7 m). Frontier cells themselves need this
  /// clearance too [m].
  double body_clearance_margin_m = -0.12;
  /// A person is asked for help only for a frontier cluster at least this long (about the
  /// robot's width: a way on that the robot fits through has a frontier that long); smaller
  /// leftovers in corners are not worth it, and with only those left exploration is done [m].
  double help_frontier_min_m = 0.7;
  /// A frontier counts (as a target, or for help) only when the unseen cells behind it are not
  /// an enclosed pocket smaller than this (a wedge at the inner corner of two seen walls): with
  /// only those left exploration is done. 0 = every frontier counts (the default: with 0.5 the
  /// closed-room test asked for the unseen patch behind its start instead of ending done) [m^2].
  double frontier_min_unknown_m2 = 0.0;
  /// Help memory with the global layer off (issue 11; choose_frontier): a trip that never moved
  /// the robot does not give its target up (held: skipped while it stays there), the watchdog
  /// asks at once when the robot was held in place, a target given up or a frontier asked for is
  /// not asked for again, and exploration is done only when every frontier in reach was looked
  /// at, or given up, retried once and failed again. Off (the default): main's blacklist (every
  /// failed trip gives its target up; any frontier left is asked for; the watchdog gives a trip
  /// up and chooses again): on the 10 help-heaviest maps (seed 1, 1200 s) on was 51.8 -> 47.4 %
  /// mean coverage with 2 new collisions (docs/core.md).
  bool help_memory = false;
  /// Frontier clusters smaller than this are ignored (speckle at wall feet) [cells].
  int frontier_min_cells = 5;
  /// Travel to a remembered frontier: waypoint reached within this [m]; give up after [s].
  double travel_waypoint_tolerance_m = 0.4;
  double travel_timeout_s = 120.0;
  /// Travel: pure pursuit aims at the farthest waypoint within this [m].
  double travel_aim_distance_m = 1.0;
  /// Travel: within this of the frontier the robot turns to face it rather than drive on (the
  /// camera sees the floor only from about 0.5 m ahead of it) [m].
  double travel_face_distance_m = 2.0;
  /// Travel gives the frontier up when the robot has not moved `travel_progress_m` for
  /// `travel_progress_timeout_s` (blocked, or a path too close to a wall) [m, s].
  double travel_progress_m = 0.3;
  double travel_progress_timeout_s = 15.0;
  /// Travel gives the frontier up when the safety filter has cut its command this long [s].
  double travel_safety_stop_timeout_s = 10.0;
  /// Facing a point (a frontier, an approach's frontier): heading error accepted [rad].
  double facing_tolerance_rad = 0.3;
  /// Approach: a turn to face the frontier that the safety filter refuses this long ends the
  /// look (the robot asks for help from where it stands) [s].
  double approach_refused_turn_s = 1.0;
  /// Approach: at the approach cell when within this of it [m].
  double approach_arrival_m = 1.0;
  /// Exploring: a robot held still (safety filter, obstacle under the stop distance) this long
  /// starts a recovery at the next planning step [s].
  double blocked_recovery_s = 3.0;
  /// Occupied cells of P within this of the robot are given to the local planner as obstacles
  /// (a door leaf that has left the view beside the robot) [m].
  double planner_memory_radius_m = 3.5;
  /// Occupied cells of P within this of the robot are obstacles for the safety filter [m], each
  /// counted this many cells nearer than its centre (a cell is a square, and the wall it holds
  /// may reach into the free cell beside it: a free cell is free by its centre) [cells].
  double safety_memory_radius_m = 2.0;
  /// 1 stops braincorp_waples_9401 seed 2's ten back-off contacts; a narrow entrance stays
  /// passable because cells holding a recent scan's point count by that point
  /// (safety_scan_memory_m); see docs/core.md.
  double safety_memory_inflation_cells = 1.0;
  /// The safety filter keeps the obstacle points of the recent scans taken within this distance
  /// of the robot; an occupied cell of P holding one counts by that point, exactly, instead of
  /// by its (inflated) centre (0: the last scan's points only) [m].
  double safety_scan_memory_m = 2.0;
  /// A turn the safety filter refuses where the robot stands: it drives straight on or back at
  /// safety_room_speed_mps to the nearest pose within safety_room_max_m from which the turn
  /// passes, rather than stand (0, the default: stand; see docs/core.md for why it is off) [m,
  /// m/s].
  double safety_room_max_m = 0.0;
  double safety_room_speed_mps = 0.15;
  /// A turn the safety filter refuses (in place, or no forward arc passes): rather than stand,
  /// the robot drives an arc turning the wanted way about a point this far to its side (speed =
  /// turn rate x radius; about the side's wheels at the robot's half width), forward first, then
  /// backward (a multi-point turn), the full then half the turn rate; each arc keeps the
  /// turn-in-place margin (0, the default: stand, as before; 0.4 measured, see docs/core.md for
  /// why it is off) [m].
  double safety_arc_radius_m = 0.0;
  /// Frontier search (frontier_search.hpp): a target at least this far from the robot [m]; none
  /// within blacklist_radius_m of a given-up target [m]; a first pass keeps the planning
  /// clearance plus path_comfort_margin_m [m]; each step costs 1 + path_wall_penalty x (1 -
  /// clearance / path_wall_distance_m) under path_wall_distance_m [-, m]; waypoints every
  /// path_waypoint_spacing_m [m].
  double frontier_min_distance_m = 1.0;
  double blacklist_radius_m = 1.0;
  double path_comfort_margin_m = 0.25;
  double path_wall_distance_m = 1.0;
  double path_wall_penalty = 4.0;
  double path_waypoint_spacing_m = 0.5;
  /// control(): the time step given to the tracking controller is capped at this [s].
  double max_control_dt_s = 0.5;
  /// A pose change between consecutive calls beyond what the robot can drive plus these is a SLAM
  /// jump (loop closure): re-anchor and re-plan [m, rad].
  double pose_jump_m = 0.3;
  double pose_jump_rad = 0.3;
  /// Stale information: control() never drives on an old plan or an old pose. The plan's frame
  /// (the last update()) is expected every `planning_period_s`; past that the command's speed
  /// falls linearly to zero at planning_period_s + `frame_age_margin_s` and stays zero until the
  /// next update(). A pose older than `max_pose_age_s` (control()'s pose_time_s) gives zero,
  /// ramping down from half that age. Stopped by the limit, so after the last frame the robot
  /// drives at most max_speed * (planning_period_s + frame_age_margin_s / 2) plus one control
  /// tick at the last command (1/2 m at the defaults and 20 Hz). The simulator sets
  /// planning_period_s from its planning rate [s; period 0.01-60, margin 0.05-10, pose 0.01-10].
  double planning_period_s = 0.5;
  double frame_age_margin_s = 0.5;
  double max_pose_age_s = 0.25;
};

}  // namespace rb5
