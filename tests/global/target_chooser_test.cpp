// Target choice on hand-drawn grids: travel along the path (not the straight line), hysteresis,
// a decaying failure memory, help needed once per place and reason, done when nothing is left.
#include "global/target_chooser.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "config/config.hpp"
#include "global/global_layer.hpp"
#include "grid_drawing.hpp"

namespace rb5 {
namespace {

// An 8 m x 5 m room (0.1 m cells), walls around, all seen free.
ExploredGrid open_room() {
  ExploredGrid grid = test::draw_grid({}, 0.1, 80);
  test::fill(grid, 0, 0, 79, 49, CellState::kOccupied);
  test::fill(grid, 1, 1, 78, 48, CellState::kFree);
  return grid;
}

// An unseen pocket: its border is a frontier (4 * side cells for a square).
void pocket(ExploredGrid& grid, int x0, int y0, int x1, int y1) {
  test::fill(grid, x0, y0, x1, y1, CellState::kUnknown);
}

// The room's right part is behind a wall with a 0.5 m gap (narrower than the robot); beyond it,
// unseen space but for a strip seen through the gap.
ExploredGrid room_behind_a_narrow_gap() {
  ExploredGrid grid = open_room();
  test::fill(grid, 40, 1, 40, 48, CellState::kOccupied);
  test::fill(grid, 40, 22, 40, 26, CellState::kFree);  // 0.5 m gap
  test::fill(grid, 41, 1, 78, 48, CellState::kUnknown);
  test::fill(grid, 41, 20, 44, 28, CellState::kFree);  // seen through the gap
  return grid;
}

Vec2 cell_centre(int ix, int iy) {
  return Vec2(0.1 * ix + 0.05, 0.1 * iy + 0.05);
}

class TargetChoiceTest : public ::testing::Test {
 protected:
  const TargetChoice& choose(ExploredGrid& grid, const Vec2& robot, double t = 0.0,
                             int reason = 1) {
    layer.update(grid);
    grid.clear_changed();
    return layer.choose(grid, robot, t, reason);
  }
  // The hand-drawn pockets here are the frontiers under test, most smaller than the default
  // min_unknown_m2: that rule is tested on its own (EnclosedPocket* below).
  static GlobalConfig every_pocket_counts() {
    GlobalConfig c;
    c.min_unknown_m2 = 0.0;
    return c;
  }
  GlobalConfig config = every_pocket_counts();
  RobotBody body;
  GlobalLayer layer{config, body};
};

TEST_F(TargetChoiceTest, TargetBehindAWallLosesToANearerOneByPath) {
  ExploredGrid grid = open_room();
  // A wall at x = 2 m, open above y = 4 m; pocket A just behind it, pocket B on the robot's
  // side, farther in a straight line.
  test::fill(grid, 20, 1, 20, 40, CellState::kOccupied);
  pocket(grid, 25, 8, 31, 14);  // A: 7 x 7, 28 frontier cells
  pocket(grid, 8, 30, 12, 34);  // B: 5 x 5, 20 frontier cells
  const Vec2 robot = cell_centre(10, 10);
  const double a_straight = (cell_centre(24, 11) - robot).norm();
  const double b_straight = (cell_centre(10, 29) - robot).norm();
  ASSERT_LT(a_straight, b_straight) << "A must be the nearer in a straight line";
  const TargetChoice& c = choose(grid, robot);
  ASSERT_EQ(c.kind, ChoiceKind::kTarget);
  EXPECT_LT((c.target_map - cell_centre(10, 32)).norm(), 0.5) << c.target_map.transpose();
  EXPECT_GT(c.travel_cost_m, b_straight - 0.2);
  // The path ends at the target and starts next to the robot.
  ASSERT_FALSE(layer.path_map().empty());
  EXPECT_LT((layer.path_map().back() - c.target_map).norm(), 1e-9);
  EXPECT_LT((layer.path_map().front() - robot).norm(), 0.6 + 1e-9);
}

TEST_F(TargetChoiceTest, NoFlipWhenASlightlyBetterTargetAppears) {
  config.switch_margin_m = 2.0;
  GlobalLayer hysteresis(config, body);
  config.switch_margin_m = 0.0;
  GlobalLayer greedy(config, body);
  for (GlobalLayer* l : {&hysteresis, &greedy}) {
    ExploredGrid grid = open_room();
    const Vec2 robot = cell_centre(40, 10);
    pocket(grid, 28, 30, 32, 34);  // B, 20 frontier cells, up and to the left
    l->update(grid);
    grid.clear_changed();
    const TargetChoice first = l->choose(grid, robot, 0.0, 1);
    ASSERT_EQ(first.kind, ChoiceKind::kTarget);
    EXPECT_LT(first.target_map.x(), 4.0);
    // C appears up and to the right, the same distance, a little larger: slightly better.
    pocket(grid, 48, 30, 53, 34);  // 22 frontier cells
    l->update(grid);
    grid.clear_changed();
    const TargetChoice second = l->choose(grid, robot, 1.0, 1);
    ASSERT_EQ(second.kind, ChoiceKind::kTarget);
    if (l == &hysteresis) {
      EXPECT_TRUE(second.kept_current);
      EXPECT_LT(second.target_map.x(), 4.0) << "kept B";
    } else {
      EXPECT_GT(second.target_map.x(), 4.0) << "without hysteresis the target flips to C";
    }
    // C grows into a much better target (a far larger unseen area): worth switching.
    pocket(grid, 48, 30, 75, 44);
    l->update(grid);
    grid.clear_changed();
    const TargetChoice third = l->choose(grid, robot, 2.0, 1);
    ASSERT_EQ(third.kind, ChoiceKind::kTarget);
    EXPECT_GT(third.target_map.x(), 4.0) << "switched to C";
    if (l == &hysteresis) {
      EXPECT_FALSE(third.kept_current) << "a switch, not the kept B";
    }
  }
}

TEST_F(TargetChoiceTest, FailedApproachIsNotChosenAgainAtOnceButLater) {
  ExploredGrid grid = open_room();
  const Vec2 robot = cell_centre(40, 10);
  pocket(grid, 33, 30, 37, 34);  // B, nearer
  pocket(grid, 60, 30, 64, 34);  // D, farther
  const TargetChoice first = choose(grid, robot, 0.0);
  ASSERT_EQ(first.kind, ChoiceKind::kTarget);
  ASSERT_LT(first.target_map.x(), 4.0);
  layer.memory().record(first.target_map, FailureKind::kApproachFailed, 0, 0.0);
  layer.chooser().clear_target();
  const TargetChoice second = layer.choose(grid, robot, 1.0, 1);
  ASSERT_EQ(second.kind, ChoiceKind::kTarget);
  EXPECT_GT(second.target_map.x(), 5.0) << "D while B's failure is fresh";
  // Ten half-lives later the penalty has decayed: B (nearer) again.
  layer.chooser().clear_target();
  const TargetChoice later = layer.choose(grid, robot, 10.0 * config.memory_half_life_s, 1);
  ASSERT_EQ(later.kind, ChoiceKind::kTarget);
  EXPECT_LT(later.target_map.x(), 4.0);
}

TEST_F(TargetChoiceTest, RepeatedFailuresGiveATargetUpForAWhile) {
  ExploredGrid grid = open_room();
  const Vec2 robot = cell_centre(40, 10);
  pocket(grid, 33, 30, 37, 34);  // the only frontier
  const TargetChoice first = choose(grid, robot, 0.0);
  ASSERT_EQ(first.kind, ChoiceKind::kTarget);
  // Each failure is recorded where the target was at the time; three in a row.
  for (int k = 0; k < 3; ++k) {
    layer.memory().record(first.target_map, FailureKind::kApproachFailed, 0, 1.0 * k);
  }
  layer.chooser().clear_target();
  // The pocket lies within memory_radius_m of the failures: given up, but still there, so not
  // "nothing left" (that ended hallway-loop at 33 %): a person is asked for it.
  const TargetChoice help = layer.choose(grid, robot, 3.0, 1);
  ASSERT_EQ(help.kind, ChoiceKind::kHelpNeeded) << to_string(help.kind);
  EXPECT_LT((help.target_map - first.target_map).norm(), 0.5);
  // Asked for already (reason 1): the robot goes again rather than ask twice or stop.
  layer.memory().record(help.target_map, FailureKind::kHelpRequested, 1, 3.0);
  const TargetChoice given_up = layer.choose(grid, robot, 4.0, 1);
  ASSERT_EQ(given_up.kind, ChoiceKind::kRetry) << to_string(given_up.kind);
  EXPECT_LT((given_up.target_map - first.target_map).norm(), 0.5);
  ASSERT_FALSE(layer.path_map().empty());
  EXPECT_LT((layer.path_map().back() - given_up.target_map).norm(), 1e-9);
  // The count decays under give_up_failures at retry_at_s: a plain target again from then on.
  EXPECT_GT(given_up.retry_at_s, 4.0);
  const double at_s = given_up.retry_at_s;
  EXPECT_EQ(layer.choose(grid, robot, at_s - 1.0, 1).kind, ChoiceKind::kRetry);
  const TargetChoice retried = layer.choose(grid, robot, at_s + 1.0, 1);
  EXPECT_EQ(retried.kind, ChoiceKind::kTarget) << to_string(retried.kind);
}

TEST_F(TargetChoiceTest, UnreachableFrontierNeedsHelpOncePerPlaceAndReason) {
  ExploredGrid grid = room_behind_a_narrow_gap();
  const Vec2 robot = cell_centre(20, 24);
  const TargetChoice& c = choose(grid, robot, 0.0, 7);
  ASSERT_EQ(c.kind, ChoiceKind::kHelpNeeded) << to_string(c.kind);
  EXPECT_GT(c.target_map.x(), 4.0);
  ASSERT_TRUE(c.has_approach);
  EXPECT_LT(c.approach_map.x(), 4.0) << "on the robot's side of the gap";
  EXPECT_LT((c.approach_map - c.target_map).norm(), 1.5);
  ASSERT_FALSE(layer.path_map().empty());
  EXPECT_LT((layer.path_map().back() - c.approach_map).norm(), 1e-9);
  // The person helped (or was asked): the same place for the same reason is not asked again.
  layer.memory().record(c.target_map, FailureKind::kHelpRequested, 7, 10.0);
  const TargetChoice again = layer.choose(grid, robot, 20.0, 7);
  EXPECT_EQ(again.kind, ChoiceKind::kNothingLeft) << to_string(again.kind);
  // Another reason is another request.
  const TargetChoice other = layer.choose(grid, robot, 20.0, 3);
  EXPECT_EQ(other.kind, ChoiceKind::kHelpNeeded);
  // Long after, the same request may be made again.
  const TargetChoice much_later = layer.choose(grid, robot, 20.0 + config.help_repeat_after_s, 7);
  EXPECT_EQ(much_later.kind, ChoiceKind::kHelpNeeded);
}

// The approach cell is at least the body's view distance from the frontier (nearer, a look from
// there says nothing: the frontier is beside or behind the camera).
TEST_F(TargetChoiceTest, TheApproachCellIsAtLeastTheViewDistanceFromTheFrontier) {
  ExploredGrid grid = room_behind_a_narrow_gap();
  const Vec2 robot = cell_centre(20, 24);
  const TargetChoice near = choose(grid, robot);
  ASSERT_TRUE(near.has_approach);
  const double nearest_m = (near.approach_map - near.target_map).norm();
  RobotBody far_view = body;
  far_view.view_min_m = nearest_m + 0.5;
  GlobalLayer far_layer{config, far_view};
  far_layer.update(grid);
  const TargetChoice& far = far_layer.choose(grid, robot, 0.0, 1);
  ASSERT_EQ(far.kind, ChoiceKind::kHelpNeeded) << to_string(far.kind);
  ASSERT_TRUE(far.has_approach);
  EXPECT_GE((far.approach_map - far.target_map).norm(), far_view.view_min_m);
  EXPECT_LT((far.approach_map - far.target_map).norm(), far_view.view_min_m + 0.3);
  RobotBody bad = body;
  bad.view_min_m = -0.1;
  EXPECT_THROW((GlobalLayer{config, bad}), std::invalid_argument);
}

TEST_F(TargetChoiceTest, HelpIsNotAskedFromASpotAPersonJustDroveTheRobotOutOf) {
  // As above: the frontier beyond a 0.5 m gap needs help; the robot was stuck at the approach
  // cell and a person drove it out. Asked again for that frontier, it asks from elsewhere, not
  // from the spot it was stuck in (on the old code: the same cell).
  ExploredGrid grid = room_behind_a_narrow_gap();
  const Vec2 robot = cell_centre(20, 24);
  const TargetChoice first = choose(grid, robot, 0.0, 7);
  ASSERT_EQ(first.kind, ChoiceKind::kHelpNeeded) << to_string(first.kind);
  ASSERT_TRUE(first.has_approach);
  layer.memory().record(first.approach_map, FailureKind::kStuckHere, 0, 10.0);
  const TargetChoice again = layer.choose(grid, robot, 20.0, 8);
  ASSERT_EQ(again.kind, ChoiceKind::kHelpNeeded) << to_string(again.kind);
  ASSERT_TRUE(again.has_approach);
  EXPECT_GT((again.approach_map - first.approach_map).norm(), config.memory_radius_m);
  EXPECT_LT(again.approach_map.x(), 4.0) << "still on the robot's side of the gap";
  ASSERT_FALSE(layer.path_map().empty());
  EXPECT_LT((layer.path_map().back() - again.approach_map).norm(), 1e-9);
  // Long after, that spot is an approach cell again.
  const TargetChoice later = layer.choose(grid, robot, 20.0 + config.help_repeat_after_s, 8);
  ASSERT_TRUE(later.has_approach);
  EXPECT_LT((later.approach_map - first.approach_map).norm(), 1e-9);
}

TEST(FailureMemory, StuckNearIsTheStuckPlacesWithinTheRadiusForAWhile) {
  GlobalConfig config;
  FailureMemory memory(config);
  memory.record(Vec2(1.0, 1.0), FailureKind::kStuckHere, 0, 5.0);
  memory.record(Vec2(5.0, 5.0), FailureKind::kHelpRequested, 0, 5.0);
  EXPECT_TRUE(memory.stuck_near(Vec2(1.0 + 0.9 * config.memory_radius_m, 1.0), 6.0));
  EXPECT_FALSE(memory.stuck_near(Vec2(1.0 + 1.1 * config.memory_radius_m, 1.0), 6.0));
  EXPECT_FALSE(memory.stuck_near(Vec2(5.0, 5.0), 6.0)) << "a help request is not a stuck place";
  EXPECT_FALSE(memory.stuck_near(Vec2(1.0, 1.0), 5.0 + config.help_repeat_after_s));
}

TEST_F(TargetChoiceTest, NothingLeftInAClosedExploredRoom) {
  ExploredGrid grid = open_room();
  const TargetChoice& c = choose(grid, cell_centre(40, 25));
  EXPECT_EQ(c.kind, ChoiceKind::kNothingLeft);
  EXPECT_EQ(c.clusters, 0U);
  EXPECT_TRUE(layer.path_map().empty());
}

TEST_F(TargetChoiceTest, SmallLeftoversAreNotWorthHelp) {
  // A 0.3 m pocket behind a closed wall: a frontier, not reachable, smaller than help_min_size_m.
  ExploredGrid grid = open_room();
  test::fill(grid, 40, 1, 40, 48, CellState::kOccupied);
  pocket(grid, 60, 25, 60, 25);  // one cell: 4 frontier cells around it, too small a cluster
  const TargetChoice& c = choose(grid, cell_centre(20, 24));
  EXPECT_EQ(c.kind, ChoiceKind::kNothingLeft) << to_string(c.kind);
}

// Only an enclosed unseen patch under the robot's footprint is left (a cell the camera never hit
// under a table, a wedge at an inner corner): nothing left, not a target nor a request for help.
// A patch as large as a small room is still a target.
TEST_F(TargetChoiceTest, EnclosedPocketSmallerThanMinUnknownIsNothingLeft) {
  GlobalConfig defaults;
  defaults.min_unknown_m2 = 0.5;  // the rule on (off by default)
  GlobalLayer with_rule{defaults, body};
  const auto choose_with_rule = [&](ExploredGrid& grid) -> const TargetChoice& {
    with_rule.update(grid);
    grid.clear_changed();
    return with_rule.choose(grid, cell_centre(20, 24), 0.0, 1);
  };
  ExploredGrid small = open_room();
  pocket(small, 50, 20, 53, 23);  // 0.16 m^2, under the default 0.5
  EXPECT_EQ(choose_with_rule(small).kind, ChoiceKind::kNothingLeft);
  // Without the rule the same patch is a target (the old answer).
  ExploredGrid same = open_room();
  pocket(same, 50, 20, 53, 23);
  EXPECT_EQ(choose(same, cell_centre(20, 24)).kind, ChoiceKind::kTarget);

  GlobalLayer fresh{defaults, body};
  ExploredGrid large = open_room();
  pocket(large, 50, 15, 59, 34);  // 2 m^2
  fresh.update(large);
  large.clear_changed();
  const TargetChoice& c = fresh.choose(large, cell_centre(20, 24), 0.0, 1);
  EXPECT_EQ(c.kind, ChoiceKind::kTarget);
  EXPECT_NEAR(c.target_map.x(), 5.0, 0.2);  // the pocket's west side
}

TEST_F(TargetChoiceTest, SearchStopsOnceNoFartherFrontierCanWin) {
  ExploredGrid grid = open_room();
  pocket(grid, 10, 22, 14, 26);  // near the robot
  const TargetChoice& c = choose(grid, cell_centre(12, 12));
  ASSERT_EQ(c.kind, ChoiceKind::kTarget);
  std::size_t free_cells = grid.free_cells();
  EXPECT_LT(c.settled_cells, free_cells / 2)
      << "settled " << c.settled_cells << " of " << free_cells;
}

TEST(GlobalConfig, OutOfRangeKeysAreNamedByTheKeyTable) {
  GlobalConfig c;
  c.switch_margin_m = -1.0;
  try {
    validate_global_config(c);
    FAIL() << "accepted a negative switch margin";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "global.switch_margin_m");
    EXPECT_NE(std::string(e.what()).find("[0, 1000]"), std::string::npos) << e.what();
  }
  // The same range as the full configuration's check (one range per key).
  Config all;
  all.global.switch_margin_m = -1.0;
  EXPECT_THROW(validate(all), ConfigError);
  // A field the Explorer takes from an explorer key is checked by that key's range.
  c = GlobalConfig{};
  c.min_cluster_cells = 0;
  try {
    validate_global_config(c);
    FAIL() << "accepted min_cluster_cells = 0";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "explorer.frontier_min_cells");
  }
  c = GlobalConfig{};
  c.memory_half_life_s = std::nan("");
  EXPECT_THROW(validate_global_config(c), std::invalid_argument);
  EXPECT_THROW(GlobalLayer(c, RobotBody{}), std::invalid_argument);
  RobotBody body;
  body.half_width_m = 0.0;
  EXPECT_THROW(GlobalLayer(GlobalConfig{}, body), std::invalid_argument);
}

}  // namespace
}  // namespace rb5
