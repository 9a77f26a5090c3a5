// The footprint safety filter on small hand-drawn obstacle sets and grids: a command that would
// bring the predicted footprint within the margin of a seen obstacle (or, turning and backing
// up, of a never-seen cell beside or behind the robot) is cut to the nearest safe one.
#include "safety/footprint_safety.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "config/config.hpp"

namespace rb5 {
namespace {

FootprintSafetyParams params(bool unknown_blocks_sweep = true) {
  Config core;
  core.explorer.unknown_blocks_sweep = unknown_blocks_sweep;
  return footprint_safety_params(core.robot, core.control, core.explorer);
}

// A wall of obstacle points across the path, `gap_m` ahead of the robot's front.
Scan wall_ahead(double gap_m) {
  const Config core;
  Scan scan;
  for (double y = -1.0; y <= 1.0; y += 0.05) {
    ScanPoint p{};
    p.point_base = Vec2(0.5 * core.robot.length_m + gap_m, y);
    scan.points.push_back(p);
  }
  return scan;
}

// Paints the cells whose centres lie in [x0, x1] x [y0, y1] (map frame) seen free.
void paint_free(ExploredGrid& grid, double x0, double y0, double x1, double y1) {
  grid.mark_footprint_free(Pose2{0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0}, 0.5 * (x1 - x0),
                           0.5 * (y1 - y0));
}

const Pose2 kOrigin{0.0, 0.0, 0.0};

// Without the turning arcs (explorer.safety_arc_radius_m 0, the default: the filter before them).
FootprintSafetyParams no_arc_params(bool unknown_blocks_sweep = true) {
  FootprintSafetyParams p = params(unknown_blocks_sweep);
  p.arc_radius_m = 0.0;
  return p;
}

// With the turning arcs at the radius measured (explorer.safety_arc_radius_m 0.4 m).
FootprintSafetyParams arc_params(bool unknown_blocks_sweep = true) {
  FootprintSafetyParams p = params(unknown_blocks_sweep);
  p.arc_radius_m = 0.4;
  return p;
}

// With room-making for refused turns (explorer.safety_room_max_m, off by default), without the
// turning arcs that come before it.
FootprintSafetyParams room_params(bool unknown_blocks_sweep = true) {
  FootprintSafetyParams p = no_arc_params(unknown_blocks_sweep);
  p.room_max_m = 0.5;
  return p;
}

TEST(FootprintSafety, StraightAheadBlockedIsSlowedAndAFarWallIsNot) {
  const WheelCommand forward{0.5, 0.0};
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  FootprintSafety near_check(params());
  near_check.set_scan(wall_ahead(0.2), kOrigin);  // 0.5 m/s x 0.6 s horizon = 0.3 m > 0.2 m
  near_check.gather(kOrigin, grid);
  const SafetyVerdict near = near_check.filter(forward, kOrigin, true);
  EXPECT_TRUE(near.stopped);
  EXPECT_LT(near.command.linear_mps, forward.linear_mps);
  EXPECT_TRUE(near_check.is_safe(near.command, kOrigin));
  EXPECT_GE(near.clearance_m, near_check.params().margin_m - 1e-9);
  EXPECT_NEAR(near_check.obstacle_ahead_m(kOrigin, 0.05), 0.2, 1e-9);
  // Without a substitute: standing still.
  EXPECT_EQ(near_check.filter(forward, kOrigin, false).command, WheelCommand{});

  FootprintSafety far_check(params());
  far_check.set_scan(wall_ahead(1.5), kOrigin);
  far_check.gather(kOrigin, grid);
  const SafetyVerdict far = far_check.filter(forward, kOrigin, true);
  EXPECT_FALSE(far.stopped);
  EXPECT_EQ(far.command, forward);
  EXPECT_NEAR(far.clearance_m, 1.5 - 0.5 * 0.6, 1e-9);  // the wall minus the horizon's travel
}

TEST(FootprintSafety, RemembersOccupiedGridCellsNearby) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  Scan scan = wall_ahead(0.2);
  scan.free_space.origin_base = Vec2(0.25, 0.0);
  scan.free_space.bearing_min_rad = -0.7;
  scan.free_space.bearing_step_rad = 0.1;
  scan.free_space.range_m.assign(14, 0.5);
  scan.free_space.observed.assign(14, true);
  scan.range_limit_m = 3.0;
  grid.mark_scan(scan, kOrigin);  // the wall's cells are occupied in the grid
  FootprintSafety check(params());
  check.set_scan(Scan{}, kOrigin);  // the wall has left the view
  check.gather(kOrigin, grid);
  EXPECT_TRUE(check.filter({0.5, 0.0}, kOrigin, true).stopped);
  FootprintSafety no_grid(params());
  no_grid.gather(kOrigin, ExploredGrid{});
  EXPECT_FALSE(no_grid.filter({0.5, 0.0}, kOrigin, true).stopped);
}

// Seen free all around except a pocket of never-seen cells beside the left rear corner (x -0.5
// to -0.1 m, y 0.45 to 0.8 m): an inner corner the camera has not seen.
ExploredGrid grid_with_unseen_corner() {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 0.42);
  paint_free(grid, -3.0, 0.42, -0.52, 3.0);
  paint_free(grid, -0.08, 0.42, 3.0, 3.0);
  paint_free(grid, -3.0, 0.82, 3.0, 3.0);
  return grid;
}

TEST(FootprintSafety, TurnInPlaceBlockedByAnUnseenCorner) {
  const ExploredGrid grid = grid_with_unseen_corner();
  FootprintSafety check(params());
  check.gather(kOrigin, grid);
  ASSERT_FALSE(check.unknown_map().empty());
  // Turning right swings the left rear corner into the pocket; turning left swings it away.
  const SafetyVerdict right = check.filter({0.0, -0.5}, kOrigin, true);
  EXPECT_TRUE(right.stopped);
  EXPECT_EQ(right.command, WheelCommand{});
  EXPECT_FALSE(check.filter({0.0, 0.5}, kOrigin, true).stopped);
  // Straight on is checked against seen obstacles only.
  EXPECT_FALSE(check.filter({0.5, 0.0}, kOrigin, true).stopped);
  // With room-making, the right turn drives on, away from the pocket, to where it passes.
  FootprintSafety roomy(room_params());
  roomy.gather(kOrigin, grid);
  const SafetyVerdict room = roomy.filter({0.0, -0.5}, kOrigin, true);
  EXPECT_TRUE(room.making_room);
  EXPECT_GT(room.command.linear_mps, 0.0);
  // Without the sweep rule the pocket is not an obstacle.
  FootprintSafety lax(params(false));
  lax.gather(kOrigin, grid);
  EXPECT_TRUE(lax.unknown_map().empty());
  EXPECT_FALSE(lax.filter({0.0, -0.5}, kOrigin, true).stopped);
}

TEST(FootprintSafety, BackOffBlockedByUnseenGroundBehind) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -0.5, -3.0, 3.0, 3.0);  // never seen behind x = -0.5 m (the rear: -0.4955)
  FootprintSafety check(params());
  check.gather(kOrigin, grid);
  EXPECT_TRUE(check.filter({-0.15, 0.0}, kOrigin, false).stopped);
  EXPECT_FALSE(check.filter({0.3, 0.0}, kOrigin, false).stopped);
  // Seen free behind too: backing off is fine.
  paint_free(grid, -3.0, -3.0, -0.5, 3.0);
  check.gather(kOrigin, grid);
  EXPECT_FALSE(check.filter({-0.15, 0.0}, kOrigin, false).stopped);
}

// A wall behind the robot known only from the grid (outside the view): its cell's centre is
// 0.15 m behind the rear, its near edge 0.1 m. Backing off 0.09 m over the horizon keeps 0.06 m
// to the centre (over the 0.05 m margin) but leaves 1 cm to the cell's edge; a cell counts a
// cell nearer than its centre with explorer.safety_memory_inflation_cells = 1 (the default), so
// the back-off is refused (braincorp_waples_9401 seed 2: the
// recovery backed into a wall beside the rear corner that the grid held a cell further out).
TEST(FootprintSafety, AWallKnownOnlyFromTheGridCountsByItsCellNotItsCentre) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  Scan wall;
  for (double y = -1.0; y <= 1.0; y += 0.05) wall.points.push_back(ScanPoint{Vec2(-0.65, y), 0, 0});
  wall.free_space.bearing_min_rad = 0.0;
  wall.free_space.bearing_step_rad = 0.01;
  wall.free_space.range_m.assign(1, 0.01);
  wall.free_space.observed.assign(1, true);
  wall.range_limit_m = 0.01;
  grid.mark_scan(wall, kOrigin);  // occupied cells centred at x = -0.65 m
  ASSERT_EQ(grid.at(Vec2(-0.65, 0.0)), CellState::kOccupied);
  const WheelCommand back{-0.15, 0.0};
  const FootprintSafetyParams cells = params();
  ASSERT_EQ(cells.memory_inflation_cells, 1.0);  // the default counts a cell as its square
  FootprintSafety check(cells);
  check.gather(kOrigin, grid);
  EXPECT_TRUE(check.filter(back, kOrigin, false).stopped);
  EXPECT_NEAR(check.clearance_m(WheelCommand{}, kOrigin), 0.65 - 0.4955 - 0.1, 1e-9);
  FootprintSafetyParams centres = params();
  centres.memory_inflation_cells = 0.0;  // the old rule: a cell is its centre point
  FootprintSafety old_rule(centres);
  old_rule.gather(kOrigin, grid);
  EXPECT_FALSE(old_rule.filter(back, kOrigin, false).stopped);
}

// freiburg_079 (Freiburg79_scan_furnitures) seed 1, 763 s and 1051 s: a remembered cell 0.1 m
// under the left side (pose drift) made the clearance now -0.1 m, and "no closer than now" then
// let a turn bring the right front corner into a wall 6 mm away. A point under the footprint
// may get no deeper, but it sets no floor for the others.
TEST(FootprintSafety, APointUnderTheFootprintDoesNotLowerTheFloorForTheOthers) {
  Scan scan;
  scan.points.push_back(ScanPoint{Vec2(0.186, 0.282), 0, 0});  // under the footprint, 0.1 m deep
  for (double x = -1.0; x <= 1.0; x += 0.05) {
    scan.points.push_back(ScanPoint{Vec2(x, -0.381 - 0.02), 0, 0});  // a wall 2 cm to the right
  }
  FootprintSafety check(params(false));
  check.set_scan(scan, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  ASSERT_LT(check.clearance_m(WheelCommand{}, kOrigin), -0.09);
  // Turning right swings the right front corner into the wall (and the point under the left side
  // out): refused. Turning left swings it away, straight on keeps 2 cm: both kept.
  EXPECT_FALSE(check.is_safe({0.0, -0.5}, kOrigin));
  EXPECT_TRUE(check.filter({0.0, -0.5}, kOrigin, true).stopped);
  EXPECT_FALSE(check.is_safe({0.3, -0.5}, kOrigin));
  EXPECT_TRUE(check.is_safe({0.3, 0.0}, kOrigin));
  // The point under the footprint itself may get shallower, never deeper (one under the front).
  Scan front;
  front.points.push_back(ScanPoint{Vec2(0.45, 0.0), 0, 0});  // 4.55 cm under the front
  FootprintSafety check_front(params(false));
  check_front.set_scan(front, kOrigin);
  check_front.gather(kOrigin, ExploredGrid{});
  EXPECT_FALSE(check_front.is_safe({0.3, 0.0}, kOrigin));   // deeper
  EXPECT_TRUE(check_front.is_safe({-0.15, 0.0}, kOrigin));  // shallower
}

// Marks the cells holding `points` (map frame) occupied.
void paint_occupied(ExploredGrid& grid, const std::vector<Vec2>& points) {
  for (const Vec2& p : points) grid.set_cell(*grid.index_of(p), CellState::kOccupied);
}

// The trap (hallway-loop after a loop closure; "wedged" in docs/core.md): the robot drove 2 m up
// a corridor, 3 cm from its left wall (closer than the margin), to 2 cm from a wall ahead; then a
// SLAM correction made every free cell of P stale, so the ground it came over counts as never
// seen. Turning (either corner swings into the side wall) and driving on are rightly refused,
// and so was backing out: the stale cells behind counted as walls. The footprints the robot
// stood on lately are free whatever the grid's epoch: backing out along them is allowed.
TEST(FootprintSafety, ARobotTooCloseToAWallAfterASlamCorrectionMayStillBackOut) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -4.0, -1.0, 2.0, 1.0);
  std::vector<Vec2> side_wall;
  for (double x = -3.95; x < 2.0; x += 0.1) side_wall.push_back(Vec2(x, 0.45));
  paint_occupied(grid, side_wall);
  const double y = 0.45 - 0.381 - 0.03;  // 3 cm from the left wall's cell centres
  Scan ahead;
  for (double v = -0.3; v <= 0.3; v += 0.05)
    ahead.points.push_back(ScanPoint{Vec2(0.5155, v), 0, 0});
  FootprintSafety check(params());
  for (double x = -2.0; x <= 0.0 + 1e-9; x += 0.02) check.gather(Pose2{x, y, 0.0}, grid);
  const Pose2 pose{0.0, y, 0.0};
  check.set_scan(ahead, pose);
  check.gather(pose, grid);
  const WheelCommand back{-0.15, 0.0};
  EXPECT_TRUE(check.is_safe(back, pose));
  // The correction: P's free cells are stale; the trail follows the correction (here none).
  grid.new_epoch();
  check.reanchor(Pose2{});
  grid.mark_footprint_free(pose, 0.4955 - 0.1, 0.381 - 0.1);  // as the explorer marks it
  check.gather(pose, grid);
  ASSERT_FALSE(check.unknown_map().empty());  // stale cells around the trail are unknown
  EXPECT_LT(check.clearance_m(WheelCommand{}, pose), check.params().margin_m);
  EXPECT_TRUE(check.is_safe(back, pose));
  EXPECT_FALSE(check.filter(back, pose, false).stopped);
  EXPECT_FALSE(check.is_safe({0.3, 0.0}, pose));   // into the wall ahead
  EXPECT_FALSE(check.is_safe({0.0, -0.5}, pose));  // the left rear corner into the side wall
  // A robot that never drove (no trail) keeps the never-seen rule behind it.
  FootprintSafety fresh(params());
  fresh.set_scan(ahead, pose);
  fresh.gather(pose, grid);
  EXPECT_FALSE(fresh.is_safe(back, pose));
}

// willow_garage_2010 seed 2, 1098.6 s (Recovering): pose drift left a remembered cell 1.2 cm
// from the left side beside the front (its square a few centimetres under the footprint), and
// "no closer than the nearest of that side now" let the recovery's back-off bring a second
// cell, behind the left rear corner, as near: its square (a real wall) under the rear corner. A
// command may not bring a cell's square (half a diagonal from its centre) or a point under the
// footprint, whatever the floor; the same back-off without the cell behind still passes.
TEST(FootprintSafety, ADriftedCellBesideTheFrontLetsNoWallBehindUnderTheFootprint) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  const Pose2 pose{0.0, 0.45 - 0.381 - 0.012, 0.0};  // 1.2 cm from the cells' centres at y 0.45
  const Vec2 beside_front(0.25, 0.45), behind_rear(-0.55, 0.45);
  const WheelCommand back{-0.15, 0.0};  // 9 cm over the horizon: the rear cell comes beside
  for (const bool wall_behind : {true, false}) {
    ExploredGrid g = grid;
    paint_occupied(g, wall_behind ? std::vector<Vec2>{beside_front, behind_rear}
                                  : std::vector<Vec2>{beside_front});
    FootprintSafety check(params());
    check.gather(pose, g);
    ASSERT_NEAR(check.clearance_m(WheelCommand{}, pose), 0.012 - 0.1, 1e-9);  // counted
    EXPECT_EQ(check.is_safe(back, pose), !wall_behind) << wall_behind;
    EXPECT_EQ(check.filter(back, pose, false).stopped, wall_behind) << wall_behind;
    // Driving on along the cells (the front one stays as near, the rear one falls behind).
    EXPECT_TRUE(check.is_safe({0.15, 0.0}, pose)) << wall_behind;
  }
}

// Freiburg79_scan_furnitures seed 1, 356 s (Travelling, 1.6 s after a hand-back): a remembered
// cell just behind the right rear corner (its centre 4 mm from the footprint, a drifted cell)
// set the right side's floor 9.6 cm under the footprint, and a left arc then swung the right
// rear corner over a scan point of the door jamb 2.5 cm away (to 9 mm under the footprint). No
// command brings a point under the footprint, whatever the floor.
TEST(FootprintSafety, ATurnBringsNoPointUnderTheFootprintWhateverTheFloor) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  const Pose2 pose{0.55, 0.05 + 0.292, 0.0};  // the cell at (0.05, 0.05): 4 mm behind the corner
  const Vec2 drifted_cell(0.05, 0.05);
  Scan jamb;
  jamb.points.push_back(ScanPoint{Vec2(-0.355, -0.406), 0, 0});  // 2.5 cm right of the side
  const WheelCommand arc{0.164, 0.8};
  for (const bool cell : {true, false}) {
    ExploredGrid g = grid;
    if (cell) paint_occupied(g, {drifted_cell});
    FootprintSafety check(params());
    check.set_scan(jamb, pose);
    check.gather(pose, g);
    ASSERT_LT(check.clearance_m(arc, pose), 0.0);  // the arc sweeps the jamb's point
    EXPECT_FALSE(check.is_safe(arc, pose)) << cell;
    const SafetyVerdict v = check.filter(arc, pose, true);
    EXPECT_TRUE(v.stopped) << cell;
    EXPECT_GE(check.clearance_m(v.command, pose),
              std::min(0.0, check.clearance_m(WheelCommand{}, pose)) - 1e-9)
        << cell;
  }
}

// hallway-tunnel's 0.9 m entrance (6.9 cm beside each side of the robot) with the grid's cells
// counted a cell nearer (explorer.safety_memory_inflation_cells = 1): the posts' cells would
// leave -3 cm, so the robot could not enter. The posts were seen by a scan 0.35 m back (now out
// of the camera's view): their cells count by the points seen there, exactly.
TEST(FootprintSafety, AnEntranceSeenByARecentScanCountsByItsPointsNotItsInflatedCells) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  Scan posts;
  for (double x = 1.0; x <= 1.5 + 1e-9; x += 0.05) {
    for (const double side : {-1.0, 1.0})
      posts.points.push_back(ScanPoint{Vec2(x, side * 0.45), 0, 0});
  }
  std::vector<Vec2> post_points;
  for (const ScanPoint& p : posts.points) post_points.push_back(p.point_base);
  paint_occupied(grid, post_points);
  const WheelCommand forward{0.3, 0.0};  // the front passes x = 1.0 within the horizon
  const Pose2 pose{0.35, 0.0, 0.0};
  for (const double memory_m : {2.0, 0.0}) {
    FootprintSafetyParams p = params();
    p.memory_inflation_cells = 1.0;
    p.scan_memory_m = memory_m;
    FootprintSafety check(p);
    check.set_scan(posts, kOrigin);
    check.gather(kOrigin, grid);
    check.set_scan(Scan{}, pose);  // the posts have left the view
    check.gather(pose, grid);
    if (memory_m > 0.0) {
      EXPECT_TRUE(check.is_safe(forward, pose));
      EXPECT_NEAR(check.clearance_m(forward, pose), 0.45 - 0.381, 1e-9);
    } else {
      EXPECT_FALSE(check.is_safe(forward, pose));  // the cells, a cell nearer
    }
  }
  // Taken farther than scan_memory_m from the robot, a scan's points no longer count.
  FootprintSafetyParams p = params();
  p.memory_inflation_cells = 1.0;
  FootprintSafety check(p);
  Scan far_posts = posts;  // the same posts seen from 2.85 m back
  for (ScanPoint& q : far_posts.points) q.point_base += Vec2(2.5, 0.0);
  check.set_scan(far_posts, Pose2{-2.5, 0.0, 0.0});
  check.set_scan(Scan{}, pose);
  check.gather(pose, grid);
  EXPECT_FALSE(check.is_safe(forward, pose));
}

TEST(FootprintSafety, ClearCaseKeepsEveryCommand) {
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  FootprintSafety check(params());
  check.set_scan(wall_ahead(2.5), kOrigin);
  check.gather(kOrigin, grid);
  for (const WheelCommand c : {WheelCommand{0.5, 0.0}, WheelCommand{0.3, 0.5},
                               WheelCommand{0.0, -0.8}, WheelCommand{-0.15, 0.0}}) {
    const SafetyVerdict v = check.filter(c, kOrigin, true);
    EXPECT_FALSE(v.stopped) << c.linear_mps << " " << c.angular_radps;
    EXPECT_EQ(v.command, c);
  }
}

TEST(FootprintSafety, AnArcTowardsAWallIsStraightenedFirst) {
  // A wall beside the robot on the left, 0.2 m from its side: a left arc brings the front
  // corner into it, driving straight on does not.
  Scan scan;
  for (double x = -1.0; x <= 3.0; x += 0.05) {
    ScanPoint p{};
    p.point_base = Vec2(x, 0.381 + 0.2);
    scan.points.push_back(p);
  }
  FootprintSafety check(params(false));
  check.set_scan(scan, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const WheelCommand arc{0.4, 0.8};
  const SafetyVerdict v = check.filter(arc, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_DOUBLE_EQ(v.command.linear_mps, arc.linear_mps);  // full speed kept
  EXPECT_LT(v.command.angular_radps, arc.angular_radps);   // less turning
  EXPECT_TRUE(check.is_safe(v.command, kOrigin));
}

// Obstacle points (base_link) on a segment from `a` to `b`, 5 cm apart.
Scan points_along(const Vec2& a, const Vec2& b) {
  Scan scan;
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.05));
  for (int i = 0; i <= n; ++i) {
    ScanPoint p{};
    p.point_base = a + (b - a) * (static_cast<double>(i) / std::max(n, 1));
    scan.points.push_back(p);
  }
  return scan;
}

Pose2 drive(const Pose2& pose, const WheelCommand& c, double dt_s) {
  Pose2 p = pose;
  p.x_m += c.linear_mps * dt_s * std::cos(pose.yaw_rad);
  p.y_m += c.linear_mps * dt_s * std::sin(pose.yaw_rad);
  p.yaw_rad += c.angular_radps * dt_s;
  return p;
}

// Ticks of the filter on `wanted` from kOrigin (20 Hz), the kept points fixed in the map: the
// distance driven until `wanted` passes unchanged (-1: it never did in `ticks`); every command
// the filter gives on the way is safe at its pose.
double driven_until_it_passes(FootprintSafety& check, const ExploredGrid& grid,
                              const WheelCommand& wanted, int ticks) {
  Pose2 pose = kOrigin;
  for (int k = 0; k < ticks; ++k) {
    check.gather(pose, grid);
    const SafetyVerdict v = check.filter(wanted, pose, true);
    if (!v.stopped) return (pose.position() - kOrigin.position()).norm();
    EXPECT_TRUE(check.is_safe(v.command, pose)) << "tick " << k;
    if (v.command == WheelCommand{}) return -1.0;
    EXPECT_TRUE(v.making_room);
    EXPECT_EQ(v.command.angular_radps, 0.0);  // straight on or back only
    pose = drive(pose, v.command, 0.05);
  }
  return -1.0;
}

TEST(FootprintSafety, ARefusedTurnDrivesOnToWhereItPasses) {
  // A wall post 0.2 m beside the right rear corner (intel_lab seed 1, 84 s: the trip's turn
  // towards a frontier behind was refused 10 s, then given up, again and again): turning left
  // in place swings that corner into it, while 10 cm further on the turn keeps the margin. The
  // old filter had no substitute for a turn in place: the robot stood.
  FootprintSafety check(room_params(false));
  check.set_scan(points_along({-0.55, -0.581}, {-0.45, -0.581}), kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const WheelCommand turn{0.0, 0.8};
  const SafetyVerdict v = check.filter(turn, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_TRUE(v.making_room);
  EXPECT_GT(v.command.linear_mps, 0.0);
  const double driven = driven_until_it_passes(check, ExploredGrid{}, turn, 100);
  EXPECT_GT(driven, 0.0);
  EXPECT_LE(driven, check.params().room_max_m);
  // Without room-making (explorer.safety_room_max_m 0, the default) the robot stands.
  FootprintSafety old(no_arc_params(false));
  old.set_scan(points_along({-0.55, -0.581}, {-0.45, -0.581}), kOrigin);
  old.gather(kOrigin, ExploredGrid{});
  EXPECT_EQ(old.filter(turn, kOrigin, true).command, WheelCommand{});
}

TEST(FootprintSafety, ARefusedTurnBacksOffWhenAWallIsAhead) {
  // A wall across the path 0.1 m ahead of the front: the front corners swing into it turning in
  // place; behind is seen free, so the robot backs off until the turn keeps the margin.
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -3.0, -3.0, 3.0, 3.0);
  FootprintSafety check(room_params());
  check.set_scan(points_along({0.5955, -1.0}, {0.5955, 1.0}), kOrigin);
  check.gather(kOrigin, grid);
  const WheelCommand turn{0.0, 0.8};
  const SafetyVerdict v = check.filter(turn, kOrigin, true);
  EXPECT_TRUE(v.making_room);
  EXPECT_LT(v.command.linear_mps, 0.0);
  const double driven = driven_until_it_passes(check, grid, turn, 100);
  EXPECT_GT(driven, 0.1);
  EXPECT_LE(driven, check.params().room_max_m);
  // Never seen behind: backing off is as blind as turning, and the robot stands.
  ExploredGrid unseen_behind(Vec2::Zero(), 20.0, 0.1);
  paint_free(unseen_behind, -0.5, -3.0, 3.0, 3.0);
  check.gather(kOrigin, unseen_behind);
  EXPECT_EQ(check.filter(turn, kOrigin, true).command, WheelCommand{});
}

TEST(FootprintSafety, NoRoomToTurnInANarrowCorridorStandsStill) {
  // Walls 0.22 m beside each side along the whole corridor (1.2 m wide): no pose within reach
  // lets the corners turn with the margin; nothing is substituted.
  Scan scan = points_along({-3.0, 0.6}, {3.0, 0.6});
  const Scan right = points_along({-3.0, -0.6}, {3.0, -0.6});
  scan.points.insert(scan.points.end(), right.points.begin(), right.points.end());
  FootprintSafety check(room_params(false));
  check.set_scan(scan, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const SafetyVerdict v = check.filter({0.0, 0.8}, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_FALSE(v.making_room);
  EXPECT_EQ(v.command, WheelCommand{});
  EXPECT_TRUE(check.is_safe({0.3, 0.0}, kOrigin));  // driving along it stays allowed
}

// Smallest footprint distance to `points` (map frame) at `pose`: the independent check that a
// run of the filter's commands never brought the robot nearer a wall than `floor_m`.
double nearest_m(const std::vector<Vec2>& points_map, const Pose2& pose) {
  double d = std::numeric_limits<double>::infinity();
  const FootprintSafetyParams p = params();
  for (const Vec2& q : points_map) {
    d = std::min(d, footprint_distance(pose.to_child(q), p.half_length_m, p.half_width_m));
  }
  return d;
}

// Filter ticks (20 Hz) on `wanted` from kOrigin, the points fixed in the map: the yaw turned
// until `wanted` passes unchanged or `ticks` run out, every command an arc turning the wanted
// way, and the nearest any point came.
struct ArcRun {
  double turned_rad = 0.0;
  double nearest_m = std::numeric_limits<double>::infinity();
  int forward_ticks = 0, backward_ticks = 0;
  bool passed = false;
};
ArcRun turn_by_arcs(FootprintSafety& check, const std::vector<Vec2>& points_map,
                    const WheelCommand& wanted, int ticks) {
  ArcRun run;
  Pose2 pose = kOrigin;
  for (int k = 0; k < ticks; ++k) {
    check.gather(pose, ExploredGrid{});
    const SafetyVerdict v = check.filter(wanted, pose, true);
    if (!v.stopped) {
      run.passed = true;
      break;
    }
    if (v.command == WheelCommand{}) break;
    EXPECT_TRUE(v.arc) << "tick " << k;
    EXPECT_GT(v.command.angular_radps * wanted.angular_radps, 0.0) << "tick " << k;
    (v.command.linear_mps > 0.0 ? run.forward_ticks : run.backward_ticks) += 1;
    pose = drive(pose, v.command, 0.05);
    run.turned_rad += v.command.angular_radps * 0.05;
    run.nearest_m = std::min(run.nearest_m, nearest_m(points_map, pose));
  }
  return run;
}

std::vector<Vec2> to_map(const Scan& scan) {
  std::vector<Vec2> out;
  for (const ScanPoint& p : scan.points) out.push_back(p.point_base);
  return out;
}

TEST(FootprintSafety, ARefusedTurnInPlaceTurnsAsASlowArc) {
  // A wall across the path 0.1 m ahead of the front, the ground behind known free (no grid, the
  // sweep rule off): turning in place swings a front corner into the wall. A backward arc about
  // a point beside the robot turning the same way holds that corner back as it swings: the robot
  // turns on instead of standing (the old filter stood; on a trip that was 403 of intel_lab seed
  // 1's 472 s standing at 2 Hz, 357 of kth_50052750 seed 1's 489 s).
  const Scan wall = points_along({0.5955, -1.0}, {0.5955, 1.0});
  const WheelCommand turn{0.0, 0.8};
  FootprintSafety old(no_arc_params(false));
  old.set_scan(wall, kOrigin);
  old.gather(kOrigin, ExploredGrid{});
  EXPECT_EQ(old.filter(turn, kOrigin, true).command, WheelCommand{});

  FootprintSafety check(arc_params(false));
  check.set_scan(wall, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const SafetyVerdict v = check.filter(turn, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_TRUE(v.arc);
  // Backward (forward is refused), about a point beside the robot: speed = rate x radius.
  EXPECT_NEAR(v.command.linear_mps, -check.params().arc_radius_m * v.command.angular_radps, 1e-12);
  EXPECT_GT(v.command.angular_radps, 0.0);
  EXPECT_GE(v.clearance_m, 0.0);
  const ArcRun run = turn_by_arcs(check, to_map(wall), turn, 200);
  EXPECT_TRUE(run.passed);  // turned until the turn in place itself passes
  EXPECT_GT(run.turned_rad, 0.0);
  EXPECT_GT(run.backward_ticks, 0);
  EXPECT_GT(run.nearest_m, check.params().margin_m);
}

TEST(FootprintSafety, APostBesideARearCornerIsPassedByAForwardArc) {
  // The wall post 0.2 m beside the right rear corner (intel_lab seed 1, 84 s: the trip's turn
  // was refused 10 s, then given up, again and again). Turning left swings that corner into it;
  // an arc about a point beside the robot carries the corner forward past the post as it swings.
  const Scan post = points_along({-0.55, -0.581}, {-0.45, -0.581});
  const WheelCommand turn{0.0, 0.8};
  FootprintSafety old(no_arc_params(false));
  old.set_scan(post, kOrigin);
  old.gather(kOrigin, ExploredGrid{});
  EXPECT_EQ(old.filter(turn, kOrigin, true).command, WheelCommand{});

  FootprintSafety check(arc_params(false));
  check.set_scan(post, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const SafetyVerdict v = check.filter(turn, kOrigin, true);
  EXPECT_TRUE(v.arc);
  EXPECT_GT(v.command.linear_mps, 0.0);  // forward first: the camera sees ahead
  const ArcRun run = turn_by_arcs(check, to_map(post), turn, 200);
  EXPECT_TRUE(run.passed);
  EXPECT_GT(run.forward_ticks, 0);
  EXPECT_GT(run.nearest_m, check.params().margin_m);
}

TEST(FootprintSafety, NoArcInANarrowCorridorStandsStill) {
  // Walls 0.22 m beside each side along the whole corridor (1.2 m wide): a corner beside a wall
  // swings out at the turn rate times the half length whatever the speed; nothing is offered.
  Scan scan = points_along({-3.0, 0.6}, {3.0, 0.6});
  const Scan right = points_along({-3.0, -0.6}, {3.0, -0.6});
  scan.points.insert(scan.points.end(), right.points.begin(), right.points.end());
  FootprintSafety check(arc_params(false));
  check.set_scan(scan, kOrigin);
  check.gather(kOrigin, ExploredGrid{});
  const SafetyVerdict v = check.filter({0.0, 0.8}, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_FALSE(v.arc);
  EXPECT_EQ(v.command, WheelCommand{});
}

TEST(FootprintSafety, ATurningArcKeepsTheTurnMarginAndTheUnseenCellsRule) {
  // Never seen behind and beside the robot (only the ground ahead seen): a backward arc is as
  // blind as turning in place; and a forward arc cannot turn the left rear corner into the
  // unseen pocket beside it. With the wall ahead (the forward arc's front corner), nothing is
  // offered and the robot stands.
  ExploredGrid grid(Vec2::Zero(), 20.0, 0.1);
  paint_free(grid, -0.5, -0.42, 3.0, 0.42);
  FootprintSafety check(arc_params());
  check.set_scan(points_along({0.6, -1.0}, {0.6, 1.0}), kOrigin);
  check.gather(kOrigin, grid);
  const SafetyVerdict v = check.filter({0.0, 0.8}, kOrigin, true);
  EXPECT_TRUE(v.stopped);
  EXPECT_FALSE(v.arc);
  EXPECT_EQ(v.command, WheelCommand{});
}

TEST(FootprintSafety, KeptPointsFollowASlamCorrection) {
  FootprintSafety check(params());
  check.set_scan(wall_ahead(0.2), kOrigin);
  check.reanchor(Pose2{0.0, 5.0, 0.0});  // the map moved the wall 5 m to the left
  check.gather(kOrigin, ExploredGrid{});
  EXPECT_FALSE(check.filter({0.5, 0.0}, kOrigin, true).stopped);
  EXPECT_NEAR(check.scan_points_map().front().y(), 4.0, 1e-9);
}

TEST(FootprintSafety, DistanceIsSignedInsideTheFootprint) {
  EXPECT_NEAR(footprint_distance(Vec2(0.0, 0.0), 0.5, 0.4), -0.4, 1e-12);
  EXPECT_NEAR(footprint_distance(Vec2(0.8, 0.0), 0.5, 0.4), 0.3, 1e-12);
  EXPECT_NEAR(footprint_distance(Vec2(0.8, 0.8), 0.5, 0.4), 0.5, 1e-12);
}

// The distance as first written (hypot everywhere outside), and the horizon's poses as
// FootprintSafety predicts them: the speed-ups (one hypot only beyond a corner, none for a pose
// clearly farther than a nearer one) must give these bit for bit.
double reference_distance(const Vec2& q, double half_length, double half_width) {
  const double ex = std::abs(q.x()) - half_length, ey = std::abs(q.y()) - half_width;
  if (ex <= 0.0 && ey <= 0.0) return std::max(ex, ey);
  return std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
}

double reference_clearance(const WheelCommand& c, const Pose2& pose, const std::vector<Vec2>& pts,
                           const FootprintSafetyParams& p) {
  constexpr int kPoses = 7;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kPoses; ++k) {
    const double t = p.horizon_s * k / (kPoses - 1);
    const double yaw = pose.yaw_rad + c.angular_radps * t;
    Pose2 q = pose;
    if (std::abs(c.angular_radps) < 1e-6) {
      q.x_m += c.linear_mps * t * std::cos(pose.yaw_rad);
      q.y_m += c.linear_mps * t * std::sin(pose.yaw_rad);
    } else {
      const double r = c.linear_mps / c.angular_radps;
      q.x_m += r * (std::sin(yaw) - std::sin(pose.yaw_rad));
      q.y_m -= r * (std::cos(yaw) - std::cos(pose.yaw_rad));
    }
    q.yaw_rad = yaw;
    for (const Vec2& pt : pts) {
      best = std::min(best, reference_distance(q.to_child(pt), p.half_length_m, p.half_width_m));
    }
  }
  return best;
}

TEST(FootprintSafety, DistanceAndClearanceAreBitForBitThePlainFormulas) {
  const FootprintSafetyParams p = params(false);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-2.0, 2.0);
  for (int n = 0; n < 2000; ++n) {
    const Vec2 q(coord(rng), coord(rng));
    ASSERT_EQ(footprint_distance(q, p.half_length_m, p.half_width_m),
              reference_distance(q, p.half_length_m, p.half_width_m))
        << q.transpose();
  }
  // Points on the footprint's axes and edges (hypot(x, 0) == |x|).
  for (const Vec2& q : {Vec2(0.0, 1.0), Vec2(1.0, 0.0), Vec2(p.half_length_m, 1.0),
                        Vec2(-1.0, p.half_width_m), Vec2(p.half_length_m, p.half_width_m)}) {
    EXPECT_EQ(footprint_distance(q, p.half_length_m, p.half_width_m),
              reference_distance(q, p.half_length_m, p.half_width_m));
  }
  const Pose2 pose{1.3, -0.7, 0.4};
  std::uniform_real_distribution<double> speed(-0.5, 0.5), turn(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    Scan scan;
    for (int k = 0; k < 60; ++k) {
      ScanPoint sp{};
      sp.point_base = Vec2(coord(rng), coord(rng));
      scan.points.push_back(sp);
    }
    FootprintSafety check(p);
    check.set_scan(scan, pose);
    check.gather(pose, ExploredGrid{});
    for (const WheelCommand c : {WheelCommand{speed(rng), turn(rng)}, WheelCommand{speed(rng), 0.0},
                                 WheelCommand{0.0, turn(rng)}}) {
      ASSERT_EQ(check.clearance_m(c, pose),
                reference_clearance(c, pose, check.scan_points_map(), p))
          << "trial " << trial << " command " << c.linear_mps << ", " << c.angular_radps;
    }
  }
}

}  // namespace
}  // namespace rb5

namespace rb5 {
namespace {

// The obstacles and never-seen cells gather() collects, by the plain rule (scan_memory_m and
// memory_radius_m hold every scan and point here; the trail holds every gather pose):
// per occupied cell of the memory window the kept point nearest the footprint (the first of
// equals), then the window's other occupied cells by centre; the unknown cells by
// Pose2::to_child per cell and per trail pose.
struct Gathered {
  std::vector<Vec2> obstacles, unknown;
};
Gathered reference_gather(const std::vector<Scan>& scans, const std::vector<Pose2>& scan_poses,
                          const Pose2& correction, const std::vector<Pose2>& trail,
                          const Pose2& pose, const ExploredGrid& grid,
                          const FootprintSafetyParams& p) {
  Gathered g;
  const auto dist = [&](const Vec2& q_base) {
    return footprint_distance(q_base, p.half_length_m, p.half_width_m);
  };
  for (const ScanPoint& sp : scans.back().points) {
    g.obstacles.push_back(correction.to_parent(scan_poses.back().to_parent(sp.point_base)));
  }
  const auto c = *grid.index_of(pose.position());
  const int r = static_cast<int>(p.memory_radius_m / grid.cell_m());
  std::vector<std::pair<GridIndex, std::size_t>> cell_point;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    for (const ScanPoint& sp : scans[s].points) {
      const Vec2 pt = correction.to_parent(scan_poses[s].to_parent(sp.point_base));
      const auto i = grid.index_of(pt);
      if (!i || std::abs(i->ix - c.ix) > r || std::abs(i->iy - c.iy) > r ||
          grid.at(*i) != CellState::kOccupied) {
        continue;
      }
      const auto it = std::find_if(cell_point.begin(), cell_point.end(),
                                   [&](const auto& e) { return e.first == *i; });
      if (it == cell_point.end()) {
        g.obstacles.push_back(pt);
        cell_point.emplace_back(*i, g.obstacles.size() - 1);
      } else if (dist(pose.to_child(pt)) < dist(pose.to_child(g.obstacles[it->second]))) {
        g.obstacles[it->second] = pt;
      }
    }
  }
  for (int iy = c.iy - r; iy <= c.iy + r; ++iy) {
    for (int ix = c.ix - r; ix <= c.ix + r; ++ix) {
      const GridIndex i{ix, iy};
      const bool has_point = std::any_of(cell_point.begin(), cell_point.end(),
                                         [&](const auto& e) { return e.first == i; });
      if (!has_point && grid.inside_bounds(i) && grid.at(i) == CellState::kOccupied) {
        g.obstacles.push_back(grid.centre_of(i));
      }
    }
  }
  constexpr double kUnknownReachExtraM = 0.1, kTrailShrinkM = 0.03;  // footprint_safety.cpp's
  const double reach =
      std::hypot(p.half_length_m, p.half_width_m) + p.turn_margin_m + kUnknownReachExtraM;
  const int ru = static_cast<int>(std::ceil(reach / grid.cell_m()));
  for (int iy = c.iy - ru; iy <= c.iy + ru; ++iy) {
    for (int ix = c.ix - ru; ix <= c.ix + ru; ++ix) {
      const GridIndex i{ix, iy};
      if (!grid.inside_bounds(i) || grid.at(i) == CellState::kOccupied) continue;
      if (grid.at(i) == CellState::kFree && grid.is_current(i)) continue;
      const Vec2 pt = grid.centre_of(i);
      const Vec2 q = pose.to_child(pt);
      const bool on_trail = std::any_of(trail.begin(), trail.end(), [&](const Pose2& t) {
        return footprint_distance(correction.compose(t).to_child(pt),
                                  p.half_length_m - kTrailShrinkM,
                                  p.half_width_m - kTrailShrinkM) < 0.0;
      });
      if ((pt - pose.position()).norm() <= reach && q.x() <= p.half_length_m && dist(q) >= 0.0 &&
          !on_trail) {
        g.unknown.push_back(pt);
      }
    }
  }
  return g;
}

// Random occupied, free and never-seen cells around the origin of a grid centred at `centre`.
ExploredGrid random_grid(const Vec2& centre, std::mt19937_64& rng) {
  ExploredGrid grid(centre, 12.0, 0.1);
  std::uniform_int_distribution<int> state(0, 3);
  const GridIndex c = *grid.index_of(Vec2::Zero());
  for (int iy = c.iy - 30; iy <= c.iy + 30; ++iy) {
    for (int ix = c.ix - 30; ix <= c.ix + 30; ++ix) {
      const int s = state(rng);
      if (s == 0) continue;  // never seen
      grid.set_cell({ix, iy}, s == 1 ? CellState::kFree : CellState::kOccupied);
    }
  }
  return grid;
}

// The cached cells of the kept points, the per-cell distances and the trail's frames give the
// plain rule's obstacles and unknown cells exactly, also after a SLAM correction (the points
// move: their cells are looked up again) and on a grid of another geometry.
TEST(FootprintSafety, GatherIsTheSameAsThePlainRuleAcrossCorrectionsAndGrids) {
  FootprintSafetyParams p = params(true);
  p.scan_memory_m = 5.0;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-2.2, 2.2);
  std::vector<Scan> scans;
  std::vector<Pose2> poses;
  FootprintSafety check(p);
  for (int s = 0; s < 12; ++s) {
    Scan scan;
    // Points on a 0.04 m lattice: several in most cells, equal distances among them.
    for (int k = 0; k < 300; ++k) {
      ScanPoint sp{};
      sp.point_base =
          Vec2(std::round(coord(rng) / 0.04) * 0.04, std::round(coord(rng) / 0.04) * 0.04);
      scan.points.push_back(sp);
    }
    const Pose2 pose{-0.9 + 0.15 * s, 0.02 * s, 0.05 * s};  // each kept beside the last
    scans.push_back(scan);
    poses.push_back(pose);
    check.set_scan(scan, pose);
  }
  const Pose2 here{0.05, 0.1, 0.3};
  const std::vector<Pose2> trail{poses[0], poses[5], poses[11], here};
  const ExploredGrid grid_a = random_grid(Vec2::Zero(), rng);
  const ExploredGrid grid_b = random_grid(Vec2(0.37, -0.21), rng);  // another cell raster
  for (const Pose2& t : trail) check.gather(t, grid_a);
  const auto expect_same = [&](const Pose2& correction, const ExploredGrid& grid, const Pose2& pose,
                               const char* what) {
    check.gather(pose, grid);
    const Gathered want = reference_gather(scans, poses, correction, trail, pose, grid, p);
    ASSERT_GT(want.obstacles.size(), scans.back().points.size() + 50) << what;
    ASSERT_GT(want.unknown.size(), 20u) << what;
    ASSERT_EQ(check.obstacles_map(), want.obstacles) << what;
    ASSERT_EQ(check.unknown_map(), want.unknown) << what;
  };
  expect_same(Pose2{}, grid_a, here, "first");
  expect_same(Pose2{}, grid_b, here, "another grid");
  const Pose2 correction{0.03, -0.02, 0.01};
  check.reanchor(correction);
  expect_same(correction, grid_b, correction.compose(here), "after a correction");
}

}  // namespace
}  // namespace rb5
